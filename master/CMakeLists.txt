# master: the evolution engine (no network, no physics), and later the
# dispatcher, the run store and the master process. Never links Bullet.
add_subdirectory(evolution)
