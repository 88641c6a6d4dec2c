# Dispatch: the scheduler (pure bookkeeping), the ZeroMQ transport, local
# worker processes, and the dispatcher that drives them.
add_library(molecube_dispatch STATIC
  deduplicator.cc
  dispatcher.cc
  dispatcher_peers.cc
  local_workers.cc
  peer_registry.cc
  physics_check.cc
  scheduler.cc
  verification.cc
  worker_tally.cc
  zmq_transport.cc
  zap_handler.cc
)
target_link_libraries(molecube_dispatch PUBLIC molecube_evolution molecube_codec PkgConfig::ZMQ)
