# common: the genome model, codecs, lattice geometry, validity, directives,
# config loading, hashing, RNG and logging. No physics, no network.
add_library(molecube_common STATIC
  body_codec.cc
  check.cc
  config.cc
  curve_keys.cc
  directive.cc
  evaluation.cc
  genome.cc
  genome_file.cc
  hash.cc
  lattice.cc
  logging.cc
  portable_math.cc
  proto_codec.cc
  random_creature.cc
  rng.cc
  sim_config.cc
  text_format.cc
  trial_spec.cc
  trials.cc
  validity.cc
  wire.cc
)
# The build id: version plus the commit being built, taken at every build
# (configure_file inside the script writes only when it changes).
add_custom_target(build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/build_info.h.in
          -DOUTPUT=${PROJECT_BINARY_DIR}/generated/common/build_info.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_info.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/common/build_info.h
  COMMENT "build id")
add_dependencies(molecube_common build_info)

target_include_directories(molecube_common PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(molecube_common
  PUBLIC molecube_proto spdlog::spdlog nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::XXHASH)
