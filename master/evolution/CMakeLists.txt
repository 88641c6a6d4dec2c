# The evolution engine: experiment config, genetic operators, selection,
# generations, statistics and the generation loop.
add_library(molecube_evolution_core STATIC
  editable_body.cc
  evolution.cc
  archive.cc
  experiment_config.cc
  generation.cc
  map_elites.cc
  operator_kind.cc
  operators.cc
  population.cc
  search.cc
  selection.cc
  statistics.cc
  verify_picked.cc
)
target_link_libraries(molecube_evolution_core PUBLIC molecube_model PRIVATE molecube_codec)

# The search algorithms (search.h): one file each under algorithms/, found
# by the glob, so that a new one edits no list here. Each registers itself
# from an object nothing references, which a static link would drop:
# molecube_evolution, what everything links, is the core with the
# algorithms linked whole (as worker/CMakeLists.txt does for the tasks).
file(GLOB algorithm_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/algorithms/*.cc)
add_library(molecube_algorithms STATIC ${algorithm_sources})
target_link_libraries(molecube_algorithms PUBLIC molecube_evolution_core PRIVATE molecube_codec)
add_library(molecube_evolution INTERFACE)
target_link_libraries(molecube_evolution INTERFACE
                      "$<LINK_LIBRARY:WHOLE_ARCHIVE,molecube_algorithms>" molecube_evolution_core)
