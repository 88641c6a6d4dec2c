# Benchmarks: built with the project, never run by ctest.
find_package(benchmark REQUIRED)
add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE molecube_sim benchmark::benchmark)
set_target_properties(sim_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bench)
