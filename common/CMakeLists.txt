# common: the genome model, codecs, lattice geometry, validity, directives,
# config loading, hashing, RNG and logging. No physics, no network.
add_library(molecube_common STATIC
  body_codec.cc
  config.cc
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
  validity.cc
)
target_include_directories(molecube_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(molecube_common
  PUBLIC molecube_proto spdlog::spdlog nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::XXHASH)
