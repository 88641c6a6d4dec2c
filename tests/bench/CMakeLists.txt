# Benchmarks: built with the project, never run by ctest.
find_package(benchmark REQUIRED)
add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE molecube_sim benchmark::benchmark)
set_target_properties(sim_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bench)

# The service as a whole: efficiency against the simulator alone, dispatch
# capacity with synthetic workers, the generation barrier, the master's own
# cost per individual (prints tables).
add_executable(service_bench service_bench.cc)
target_link_libraries(service_bench PRIVATE molecube_master molecube_sim)
target_compile_definitions(service_bench PRIVATE MOLECUBE_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                 MOLECUBE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(service_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bench)
add_dependencies(service_bench molecube-worker)
