# worker: the Bullet simulator (a library shared with the viewer and
# molecube-sim, the replay recording and its scene included: they need no
# OpenGL) and the worker executables.
add_library(molecube_sim_core STATIC
  sim/creature_layout.cc
  sim/controller.cc
  sim/controllers/molecube_tree.cc
  sim/articulated_solver.cc
  sim/articulated_tree.cc
  sim/connectors.cc
  sim/creature_solver.cc
  sim/creature_world.cc
  sim/face_contacts.cc
  sim/fitness.cc
  sim/ground_contacts.cc
  sim/joint_system.cc
  sim/group_bodies.cc
  sim/hull_distance.cc
  sim/molecube_shape.cc
  sim/replay/recording.cc
  sim/replay/replay_json.cc
  sim/replay/scene.cc
  sim/replay/upright_frame.cc
  sim/scene_layout.cc
  sim/self_collision.cc
  sim/servo_loop.cc
  sim/episode.cc
  sim/simulator.cc
  sim/slot_assignment.cc
  sim/stage_track.cc
  sim/task.cc
  sim/terrain.cc
  sim/terrain_cache.cc
  sim/tree_factor.cc
  sim/weld_parts.cc
  sim/world_settings.cc
)
# The articulated tree's linear algebra is Eigen's templates, which cost
# 10-30x unoptimised: in a Debug build (the checked build's) these files
# are compiled with -O1, asserts and sanitizers still on.
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set_source_files_properties(sim/articulated_solver.cc sim/articulated_tree.cc
                              sim/representations/articulated_world.cc sim/tree_factor.cc
                              PROPERTIES COMPILE_OPTIONS "-O1")
endif()

target_link_libraries(molecube_sim_core PUBLIC molecube_codec PkgConfig::BULLET Eigen3::Eigen)

# The tasks (worker/sim/task.h), the controllers' runtimes
# (worker/sim/controller.h) and the representations' worlds
# (worker/sim/creature_world.h): one file (pair) each under sim/tasks/,
# sim/controllers/ and sim/representations/, found by the glob, so that a new kind edits no
# list here. Each registers itself by name from an object nothing
# references, which a static link would drop: molecube_sim, what
# everything links, is the core with these kinds linked whole (as their
# settings are, common/CMakeLists.txt; a cycle of whole archives would
# define every symbol twice).
file(GLOB kind_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/tasks/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/sim/controllers/*_controller.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/sim/representations/*.cc)
add_library(molecube_sim_kinds STATIC ${kind_sources})
target_link_libraries(molecube_sim_kinds PUBLIC molecube_sim_core)

# A creature as URDF, MJCF or SDF (sim/export/export_formats.h): text the
# project writes itself, so it needs none of those formats' libraries.
add_library(molecube_export STATIC
  sim/export/export_files.cc
  sim/export/export_model.cc
  sim/export/mjcf_writer.cc
  sim/export/sdf_writer.cc
  sim/export/sidecar_json.cc
  sim/export/stl_writer.cc
  sim/export/urdf_writer.cc
)
target_link_libraries(molecube_export PUBLIC molecube_sim_core molecube_codec)

# MUJOCO's world (sim/mujoco/, docs/cross-engine.md): the export's MJCF
# compiled and stepped by MuJoCo, registered as the kinds are.
set(mujoco_world "")
if(MOLECUBE_MUJOCO)
  add_library(molecube_mujoco STATIC sim/mujoco/mujoco_world.cc)
  target_link_libraries(molecube_mujoco PUBLIC molecube_export molecube_mujoco_library)
  set(mujoco_world "$<LINK_LIBRARY:WHOLE_ARCHIVE,molecube_mujoco>")
endif()
add_library(molecube_sim INTERFACE)
target_link_libraries(molecube_sim INTERFACE "$<LINK_LIBRARY:WHOLE_ARCHIVE,molecube_sim_kinds>"
                                             ${mujoco_world} molecube_export molecube_sim_core)

# molecube-sim's work, a library under its command line (sim_main.cc).
add_library(molecube_sim_command STATIC sim_command.cc)
target_link_libraries(molecube_sim_command PUBLIC molecube_sim molecube_codec molecube_export
                                           PRIVATE CLI11::CLI11)
add_executable(molecube-sim sim_main.cc)
target_link_libraries(molecube-sim PRIVATE molecube_sim_command CLI11::CLI11)

# The worker process: the ZeroMQ transport, the service loop, main.
add_library(molecube_worker STATIC
  job_queue.cc
  run_worker.cc
  service.cc
  synthetic_evaluator.cc
  task_evaluator.cc
  worker_cli.cc
  zmq_worker_transport.cc
)
target_link_libraries(molecube_worker PUBLIC molecube_sim molecube_codec PkgConfig::ZMQ PRIVATE CLI11::CLI11)

add_executable(molecube-worker worker_main.cc)
target_link_libraries(molecube-worker PRIVATE molecube_worker)
