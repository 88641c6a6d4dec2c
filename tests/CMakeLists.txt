# Unit and property tests (ctest label "unit"), mirroring the sources;
# benchmarks live in tests/bench and are not part of the default run.
find_package(GTest REQUIRED)
include(GoogleTest)

# molecube_test(NAME LIBRARY SOURCES...): one test executable per library.
function(molecube_test name library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_compile_definitions(${name} PRIVATE MOLECUBE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(bench)
if(MOLECUBE_FUZZ)
  add_subdirectory(fuzz)
endif()

molecube_test(common_tests molecube_codec
  common/body_codec_test.cc
  common/config_test.cc
  common/controller_test.cc
  common/descriptors_test.cc
  common/portable_math_test.cc
  common/curve_keys_test.cc
  common/genome_file_test.cc
  common/lattice_test.cc
  common/legacy_kind_names_test.cc
  common/random_creature_test.cc
  common/rng_test.cc
  common/stop_token_test.cc
  common/trials_test.cc
  common/validity_test.cc
  common/wire_test.cc
)
molecube_test(worker_tests molecube_sim
  worker/connectors_test.cc
  worker/control_rate_test.cc
  worker/controller_test.cc
  worker/episode_test.cc
  worker/face_contacts_test.cc
  worker/hull_distance_test.cc
  worker/physics_test.cc
  worker/molecube_shape_test.cc
  worker/articulated_tree_test.cc
  worker/joint_system_test.cc
  worker/motor_test.cc
  worker/servo_loop_test.cc
  worker/scene_test.cc
  worker/simulator_test.cc
  worker/build_task_test.cc
  worker/slot_assignment_test.cc
  worker/stage_track_test.cc
  worker/task_test.cc
  worker/terrain_cache_test.cc
)
# The tests read genome and config files: the codec beside the model.
target_link_libraries(worker_tests PRIVATE molecube_codec molecube_evolution)  # the toy controller runs the operators
# With MuJoCo (MOLECUBE_MUJOCO, which the bootstrap sees to): the physics
# validation suite in MuJoCo's world (label "mujoco", not in the default
# run: its figures are printed, and not all are within the suite's
# tolerances yet; docs/cross-engine.md), and the export (worker/sim/export/)
# read back by each format's own parser: urdfdom (liburdfdom-dev),
# libsdformat (libsdformat-dev) and MuJoCo, with MUJOCO's world tests;
# check_urdf is liburdfdom-tools'.
if(MOLECUBE_MUJOCO)
  add_executable(mujoco_physics_tests worker/physics_test.cc)
  target_link_libraries(mujoco_physics_tests PRIVATE molecube_sim molecube_codec GTest::gtest
                                                     GTest::gtest_main)
  target_include_directories(mujoco_physics_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(mujoco_physics_tests PRIVATE MOLECUBE_PHYSICS_MUJOCO
                                                          MOLECUBE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(mujoco_physics_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                        ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME mujoco_physics COMMAND mujoco_physics_tests)
  set_tests_properties(mujoco_physics PROPERTIES LABELS mujoco TIMEOUT 600)

  find_package(sdformat12 REQUIRED)
  pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
  molecube_test(export_tests molecube_sim worker/export_test.cc worker/mujoco_world_test.cc)
  target_link_libraries(export_tests PRIVATE molecube_codec molecube_mujoco_library
                                             sdformat12::sdformat12 PkgConfig::URDFDOM)
else()
  message(WARNING "MuJoCo (libmujoco-dev) is not installed: no export or MUJOCO tests "
                  "(deploy/bootstrap.sh installs it)")
endif()
# The worker service over a fake master (tests/worker/fake_master.h).
molecube_test(worker_service_tests molecube_worker worker/service_test.cc)
# The replay and the frame it is drawn in (no OpenGL: built without the viewer too).
molecube_test(replay_tests molecube_sim
  worker/replay/recording_test.cc
  worker/replay/replay_json_test.cc
  worker/replay/upright_frame_test.cc
)
target_link_libraries(replay_tests PRIVATE molecube_codec)  # the tests read genome files
# The evolution engine links no physics: its tests prove it builds without.
molecube_test(master_tests molecube_evolution
  master/archive_test.cc
  master/controller_operators_test.cc
  master/editable_body_test.cc
  master/evolution_test.cc
  master/experiment_config_test.cc
  master/generation_test.cc
  master/map_elites_test.cc
  master/operators_test.cc
)
target_link_libraries(master_tests PRIVATE molecube_codec)
molecube_test(dispatch_tests molecube_dispatch
  master/dispatch_parts_test.cc
  master/worker_pool_test.cc
  master/scheduler_test.cc
)
molecube_test(master_process_tests molecube_master
  master/dashboard_test.cc
  master/process_host_test.cc
  master/seed_statistics_test.cc
  master/run_dir_lock_test.cc
  master/run_store_test.cc
  master/store_writer_test.cc
)

# The model cannot include protobuf (common/CMakeLists.txt): a file that
# tries does not compile with the model's include path.
add_test(NAME model_cannot_include_protobuf
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only
          "-I$<JOIN:$<TARGET_PROPERTY:molecube_model,INTERFACE_INCLUDE_DIRECTORIES>,;-I>"
          ${CMAKE_CURRENT_SOURCE_DIR}/common/model_includes_proto.cc
  COMMAND_EXPAND_LISTS)
set_tests_properties(model_cannot_include_protobuf PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "molecube/v1/genome.pb.h: No such file")

# The layers point one way (tools/check_layers.py): no part includes or
# links one above it, and the check fails on a copy that does.
add_test(NAME tools_check_layers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_check_layers.py)
set_tests_properties(tools_check_layers PROPERTIES LABELS unit
  ENVIRONMENT "MOLECUBE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# molecube-sim as a user runs it: the JSON keys, the sizing mode, and the
# message for a file that is not there (the exit code is checked by
# sim_cli_missing_file_fails).
add_test(NAME sim_cli_walker_json
         COMMAND molecube-sim ${PROJECT_SOURCE_DIR}/examples/walker.pbtxt --json)
set_tests_properties(sim_cli_walker_json PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "\"dx_modules\":-?[0-9].*\"dy_modules\":[0-9].*\"fitness\":[0-9].*\"modules\":4.*\"status\":\"OK\",\"steps\":1200,\"task\":\"LOCOMOTION\",\"trials\":\\[{\"dx_modules\":.*\"trial\":0}\\],\"wall_ms\":")
add_test(NAME sim_cli_random COMMAND molecube-sim --random 3 --count 2 --seed 7 --json)
set_tests_properties(sim_cli_random PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "\"median_wall_ms\":")
add_test(NAME sim_cli_missing_file COMMAND molecube-sim /nonexistent/genome.pbtxt)
set_tests_properties(sim_cli_missing_file PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "/nonexistent/genome.pbtxt: cannot open")
add_test(NAME sim_cli_missing_file_fails COMMAND molecube-sim /nonexistent/genome.pbtxt)
set_tests_properties(sim_cli_missing_file_fails PROPERTIES LABELS unit WILL_FAIL TRUE)

# Test-only builds of the programs, for the integration tests: a master that
# stops itself at chosen points (the crash tests kill it exactly there), a
# worker that lies and one whose physics differ. Beside the real programs in
# bin/, never installed.
add_executable(molecube-test-master integration/test_master_main.cc)
target_link_libraries(molecube-test-master PRIVATE molecube_master)
add_executable(molecube-test-lying-worker integration/lying_worker_main.cc)
target_link_libraries(molecube-test-lying-worker PRIVATE molecube_worker)
add_executable(molecube-test-other-physics-worker integration/other_physics_worker_main.cc)
target_link_libraries(molecube-test-other-physics-worker PRIVATE molecube_worker)
set_target_properties(molecube-test-master molecube-test-lying-worker molecube-test-other-physics-worker PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Integration tests (label "integration"): real master and worker processes
# over loopback TCP, real physics, real signals; one ctest test per class of
# a script in tests/integration/. Debian's python3 with python3-zmq
# (installed by deploy/bootstrap.sh) runs them. Each starts processes on both
# cores, so they run one at a time.
function(molecube_integration_tests prefix script)
  foreach(case ${ARGN})
    add_test(NAME ${prefix}_${case}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/integration/${script} ${case})
    set_tests_properties(${prefix}_${case} PROPERTIES
      LABELS integration TIMEOUT 300 RUN_SERIAL TRUE
      ENVIRONMENT "MOLECUBE_BIN=${CMAKE_BINARY_DIR}/bin;MOLECUBE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endfunction()
molecube_integration_tests(integration test_service.py
  EndToEnd Reproducibility Faults BadPeers MasterGone WorkerProtocol NoChildLeftBehind)
molecube_integration_tests(integration_store test_run_store.py CrashSafety OneMaster OldRunDirs
                           OtherPhysicsVersion ResumeRules RefusedInput Report)
molecube_integration_tests(integration_viewer test_viewer.py Frames Fitness BadInput)
molecube_integration_tests(integration_security test_security.py Security VerifyElites)
molecube_integration_tests(integration_golden test_golden.py GoldenExamples GoldenRun)
molecube_integration_tests(integration_physics test_physics_check.py OtherPhysics)
molecube_integration_tests(integration_map_elites test_map_elites.py MapElites VerifyElites)
molecube_integration_tests(integration_robust test_robust_fitness.py SameTrials Resume VerifyTrials CreatureFile)
molecube_integration_tests(integration_controllers test_controllers.py Determinism QuickExperiments
                           ToyController)
molecube_integration_tests(integration_algorithms test_algorithms.py ToyAlgorithm UnknownAlgorithm)
molecube_integration_tests(integration_tasks test_tasks.py Determinism QuickExperiments ToyTask
                           BadTaskSettings)
molecube_integration_tests(integration_connectors test_connectors.py Determinism CreatureFile)
molecube_integration_tests(integration_build test_build.py Determinism CreatureFile Builder)
molecube_integration_tests(integration_export test_export.py Export)

# Cluster tests (label "cluster", not in the default run; .ci/run runs them
# when it can install Slurm): a real single-node Slurm cluster runs the
# project's own sbatch script. Exit 77 means skipped, with the reason printed.
add_test(NAME cluster_slurm COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cluster/test_slurm.py)
set_tests_properties(cluster_slurm PROPERTIES
  LABELS cluster TIMEOUT 900 RUN_SERIAL TRUE SKIP_RETURN_CODE 77
  ENVIRONMENT "MOLECUBE_BIN=${CMAKE_BINARY_DIR}/bin;MOLECUBE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
add_test(NAME cluster_network_faults
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cluster/test_network_faults.py)
set_tests_properties(cluster_network_faults PROPERTIES
  LABELS cluster TIMEOUT 900 RUN_SERIAL TRUE SKIP_RETURN_CODE 77
  ENVIRONMENT "MOLECUBE_BIN=${CMAKE_BINARY_DIR}/bin;MOLECUBE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
add_test(NAME cluster_ssh COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cluster/test_ssh.py)
set_tests_properties(cluster_ssh PROPERTIES
  LABELS cluster TIMEOUT 300 RUN_SERIAL TRUE SKIP_RETURN_CODE 77
  ENVIRONMENT "MOLECUBE_BIN=${CMAKE_BINARY_DIR}/bin;MOLECUBE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
molecube_integration_tests(integration_deploy test_deploy_files.py DeployFiles InstallRules)
molecube_integration_tests(integration_cli test_exit_codes.py ExitCodes)
molecube_integration_tests(integration_dashboard test_dashboard.py Api Serve ReadOnlyRunDir Images Browser
                           BrowserAssembly BrowserBuild)
molecube_integration_tests(integration_campaign test_campaign_report.py CampaignReport)
molecube_integration_tests(integration_campaign_run test_campaign.py SameAsSolo CampaignInput
                           VerifyElites)

# Container tests (labels "container" and "cluster"; not in the default run,
# and .ci/run leaves them out of its cluster tests, whose time they would
# more than double): the runtime image, the Kubernetes manifests,
# the systemd unit and the Debian package, run for real by podman. The
# fixture test container_setup builds the image, the packages and the local
# reference run once per test run. Exit 77 only when podman cannot run.
#   deploy/bootstrap.sh --with-cluster-tests && ctest --test-dir build -L container
function(molecube_container_test name script)
  add_test(NAME ${name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/container/${script})
  set_tests_properties(${name} PROPERTIES
    LABELS "container;cluster" TIMEOUT 1800 RUN_SERIAL TRUE SKIP_RETURN_CODE 77
    ENVIRONMENT "MOLECUBE_BIN=${CMAKE_BINARY_DIR}/bin;MOLECUBE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()
molecube_container_test(container_setup test_setup.py)
set_tests_properties(container_setup PROPERTIES FIXTURES_SETUP container TIMEOUT 3600)
foreach(test image kube systemd package)
  molecube_container_test(container_${test} test_${test}.py)
  set_tests_properties(container_${test} PROPERTIES FIXTURES_REQUIRED container)
endforeach()
