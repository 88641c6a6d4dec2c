# molecube-evo: evolution of virtual modular robots (molecubes) in Bullet,
# as a master-worker service. One library target per folder; executables in
# build/bin/.
cmake_minimum_required(VERSION 3.25)
project(molecube_evo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Reproducibility across a cluster: one binary's results must equal another
# machine's, so no -march=native, and no fused multiply-adds in our own code
# (they change trajectories; see docs/simulation.md).
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                    -ffp-contract=off)

option(MOLECUBE_WERROR "Treat compiler warnings as errors" OFF)
if(MOLECUBE_WERROR)
  add_compile_options(-Werror)
endif()

# A checked build for the tests: AddressSanitizer and UBSan (with a Debug
# build type, so that asserts run too). .ci/run builds the unit tests so.
option(MOLECUBE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
if(MOLECUBE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets (tests/fuzz): the decoders and parsers under address and
# undefined-behaviour sanitizers, the libraries instrumented for coverage.
option(MOLECUBE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(MOLECUBE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MOLECUBE_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)     # libbullet-dev
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)  # libxxhash-dev
pkg_check_modules(ZMQ REQUIRED IMPORTED_TARGET libzmq)        # libzmq3-dev (+ cppzmq-dev headers)
find_package(Protobuf REQUIRED)                                # libprotobuf-dev, protobuf-compiler
find_package(spdlog REQUIRED)                                  # libspdlog-dev
find_package(CLI11 REQUIRED)                                   # libcli11-dev
find_package(nlohmann_json 3 REQUIRED)                         # nlohmann-json3-dev
find_package(Eigen3 3.3 REQUIRED NO_MODULE)                    # libeigen3-dev

# A server-only build (the runtime image's build stage): no viewer (no
# OpenGL) and no tests (no GoogleTest), so it needs fewer packages.
option(MOLECUBE_VIEWER "Build molecube-view (needs OpenGL, freeglut, libpng)" ON)
include(CMakeDependentOption)
cmake_dependent_option(MOLECUBE_TESTS "Build the tests and benchmarks" ON "MOLECUBE_VIEWER" OFF)

# The Python package (python/, docs/python.md), for Debian's /usr/bin/python3.
# Off in a server-only build. Its module holds the libraries' code, which must
# then be position-independent (no semantic interposition: calls within a
# library stay direct, as in the programs).
cmake_dependent_option(MOLECUBE_PYTHON "Build the Python package (needs python3-dev, pybind11-dev)"
                       ON "MOLECUBE_VIEWER" OFF)
if(MOLECUBE_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

# MuJoCo (libmujoco-dev), for the MUJOCO representation
# (worker/sim/mujoco/, docs/cross-engine.md): on when it is present, which
# the bootstrap sees to. Found by hand: Debian's CMake package names a qhull
# include directory that libmujoco-dev does not pull in.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  set(mujoco_present ON)
else()
  set(mujoco_present OFF)
endif()
option(MOLECUBE_MUJOCO "Build the MUJOCO representation (needs libmujoco-dev)" ${mujoco_present})
if(MOLECUBE_MUJOCO)
  if(NOT mujoco_present)
    message(FATAL_ERROR "MOLECUBE_MUJOCO is on, but libmujoco-dev is not installed")
  endif()
  add_library(molecube_mujoco_library INTERFACE)
  target_include_directories(molecube_mujoco_library SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(molecube_mujoco_library INTERFACE ${MUJOCO_LIBRARY})
endif()

include(GNUInstallDirs)
enable_testing()

add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(worker)
add_subdirectory(master)
add_subdirectory(viewer)  # molecube-view, with MOLECUBE_VIEWER
if(MOLECUBE_PYTHON)
  add_subdirectory(python)
endif()
if(MOLECUBE_TESTS)
  add_subdirectory(tests)
endif()

include(deploy/install.cmake)
