# common, in two targets, so that the model cannot include protobuf:
# - molecube_model: the genome model, lattice geometry, validity, directives,
#   trials, hashing, RNG, logging, checks. No protobuf, no physics, no network.
# - molecube_codec: the formats at the edges, on top of the model: protobuf
#   codecs (wire envelopes, genomes, configs), text-format files, key files.
# Only molecube_codec links molecube_proto, whose include dir holds the
# generated *.pb.h: a model file that includes one does not compile.
add_library(molecube_model STATIC
  body_codec.cc
  check.cc
  descriptors.cc
  controller.cc
  directive.cc
  evaluation.cc
  genome.cc
  hash.cc
  lattice.cc
  logging.cc
  portable_math.cc
  random_creature.cc
  representation.cc
  rng.cc
  run_program.cc
  sim_config.cc
  stage_spec.cc
  stop_token.cc
  task_spec.cc
  trial_spec.cc
  trials.cc
  validity.cc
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
add_dependencies(molecube_model build_info)
target_include_directories(molecube_model PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(molecube_model
  PUBLIC spdlog::spdlog nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::XXHASH)

add_library(molecube_codec STATIC
  config.cc
  curve_keys.cc
  genome_file.cc
  legacy_kind_names.cc
  proto_codec.cc
  text_format.cc
  wire.cc
)
target_link_libraries(molecube_codec PUBLIC molecube_model molecube_proto)

# The seams' kinds, settings side (common/task_spec.h, common/controller.h,
# common/representation.h): one file pair each under tasks/, controllers/
# and representations/, found by the glob, so that a new kind edits no list
# here. Each registers itself from a namespace-scope object that nothing
# references, which a static link would drop: the library is linked whole
# wherever the codec is, so every program has every kind (the registry
# tests, e.g. Tasks.EveryBuiltInTaskIsRegisteredWithItsRuntime, fail
# otherwise).
file(GLOB kind_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tasks/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/controllers/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/representations/*.cc)
add_library(molecube_kinds STATIC ${kind_sources})
target_link_libraries(molecube_kinds PUBLIC molecube_model molecube_proto)
if(MOLECUBE_MUJOCO)  # MUJOCO's settings say whether its world is built
  set_source_files_properties(representations/mujoco_spec.cc PROPERTIES
                              COMPILE_DEFINITIONS MOLECUBE_MUJOCO)
endif()
target_link_libraries(molecube_codec PUBLIC "$<LINK_LIBRARY:WHOLE_ARCHIVE,molecube_kinds>")
