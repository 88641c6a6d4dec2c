# The evolution engine: experiment config, genetic operators, selection,
# generations, statistics and the generation loop.
add_library(molecube_evolution STATIC
  editable_body.cc
  evolution.cc
  archive.cc
  experiment_config.cc
  generation.cc
  map_elites.cc
  operator_kind.cc
  operators.cc
  population.cc
  selection.cc
  statistics.cc
  verify_picked.cc
)
target_link_libraries(molecube_evolution PUBLIC molecube_model PRIVATE molecube_codec)
