# libFuzzer targets (clang only): cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
# -DMOLECUBE_FUZZ=ON, then build-fuzz/tests/fuzz/fuzz_* corpus/ -runs=10000000.
# docs/reliability.md has the figures and how to run them.
foreach(target fuzz_envelope fuzz_genome fuzz_config)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE molecube_evolution molecube_codec)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/fuzz)
endforeach()
