# common: the genome model, codecs, lattice geometry, validity, directives,
# config loading, hashing, RNG and logging. No physics, no network.
add_library(molecube_common STATIC
  body_codec.cc
  config.cc
  curve_keys.cc
  directive.cc
  evaluation.cc
  genome.cc
  genome_file.cc
  hash.cc
  lattice.cc
  logging.cc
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
# The build id: version plus the commit the build was configured at.
execute_process(COMMAND git rev-parse --short HEAD
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE MOLECUBE_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT MOLECUBE_GIT_COMMIT)
  set(MOLECUBE_GIT_COMMIT "unknown")
endif()
set(MOLECUBE_BUILD_ID "${PROJECT_VERSION}+${MOLECUBE_GIT_COMMIT}")
configure_file(build_info.h.in ${PROJECT_BINARY_DIR}/generated/common/build_info.h @ONLY)

target_include_directories(molecube_common PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(molecube_common
  PUBLIC molecube_proto spdlog::spdlog nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::XXHASH)
