# Dispatch: the scheduler (pure bookkeeping), the ZeroMQ transport, local
# worker processes, and the dispatcher that drives them.
add_library(molecube_dispatch STATIC
  dispatcher.cc
  local_workers.cc
  scheduler.cc
  transport.cc
  zap_handler.cc
)
target_link_libraries(molecube_dispatch PUBLIC molecube_evolution PkgConfig::ZMQ)
