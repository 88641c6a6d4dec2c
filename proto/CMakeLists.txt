# Generated protobuf code for package molecube.v1. Only the codec files of
# common/ and the transports include these headers.
set(MOLECUBE_PROTOS
  molecube/v1/genome.proto
  molecube/v1/sim_config.proto
  molecube/v1/evaluation.proto
  molecube/v1/experiment.proto
  molecube/v1/wire.proto
  molecube/v1/creature.proto
)
set(generated_sources)
foreach(proto ${MOLECUBE_PROTOS})
  get_filename_component(stem ${proto} NAME_WE)
  get_filename_component(dir ${proto} DIRECTORY)
  set(out_cc ${CMAKE_CURRENT_BINARY_DIR}/${dir}/${stem}.pb.cc)
  set(out_h ${CMAKE_CURRENT_BINARY_DIR}/${dir}/${stem}.pb.h)
  add_custom_command(
    OUTPUT ${out_cc} ${out_h}
    COMMAND protobuf::protoc --cpp_out=${CMAKE_CURRENT_BINARY_DIR}
            -I ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${proto}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${proto} protobuf::protoc
    COMMENT "protoc ${proto}")
  list(APPEND generated_sources ${out_cc})
endforeach()

add_library(molecube_proto STATIC ${generated_sources})
target_include_directories(molecube_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(molecube_proto PUBLIC protobuf::libprotobuf)
# Generated code is not ours to warn about.
target_compile_options(molecube_proto PRIVATE -w)
