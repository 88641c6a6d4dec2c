# master: the evolution engine (no network, no physics), the worker pool,
# and the master process. Never links Bullet.
add_subdirectory(evolution)
add_subdirectory(dispatch)
add_subdirectory(store)
add_subdirectory(dashboard)
add_subdirectory(campaign)

add_library(molecube_master STATIC experiment.cc master_cli.cc master_service.cc process_host.cc progress.cc
            run_dir_lock.cc run_session.cc serve.cc summary.cc campaign_run.cc)
target_link_libraries(molecube_master PUBLIC molecube_dispatch molecube_store molecube_dashboard
                      molecube_campaign PRIVATE CLI11::CLI11)

add_executable(molecube-master master_main.cc)
target_link_libraries(molecube-master PRIVATE molecube_master)
