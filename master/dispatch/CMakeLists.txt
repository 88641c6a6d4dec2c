# Dispatch: the scheduler (pure bookkeeping), the ZeroMQ transport, local
# worker processes, the worker pool whose loop drives them, and the runs'
# queues that submit to it.
add_library(molecube_dispatch STATIC
  deduplicator.cc
  local_workers.cc
  peer_registry.cc
  physics_check.cc
  run_queue.cc
  scheduler.cc
  verification.cc
  worker_pool.cc
  worker_pool_peers.cc
  worker_tally.cc
  zmq_transport.cc
  zap_handler.cc
)
target_link_libraries(molecube_dispatch PUBLIC molecube_evolution molecube_codec PkgConfig::ZMQ)
