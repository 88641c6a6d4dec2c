# The Python package molecube (docs/python.md): the module _molecube, built
# with pybind11 against the programs' own libraries, and the package's
# Python files, into build/python/molecube/, so that
#   PYTHONPATH=build/python /usr/bin/python3 -c 'import molecube'
# works from the build tree. Built for Debian's /usr/bin/python3 (the
# python3 first on PATH may be another build).
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the package is built for")
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)  # python3-dev
find_package(pybind11 2.10 CONFIG REQUIRED)                                  # pybind11-dev

set(package_dir ${PROJECT_BINARY_DIR}/python/molecube)
# NO_EXTRAS: no link-time optimisation or stripping, so the simulator's code
# is the programs' (the same fitness bits).
pybind11_add_module(_molecube MODULE NO_EXTRAS
  bindings/archive_bindings.cc
  bindings/module.cc
  bindings/config_bindings.cc
  bindings/env_bindings.cc
  bindings/genome_bindings.cc
  bindings/record.cc
  bindings/simulate_bindings.cc
)
target_link_libraries(_molecube PRIVATE molecube_sim molecube_store molecube_evolution molecube_codec)
set_target_properties(_molecube PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${package_dir}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The package's Python files, copied beside the module on every build.
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/molecube/*.py)
set(copied)
foreach(source ${package_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${package_dir}/${name}
                     DEPENDS ${source})
  list(APPEND copied ${package_dir}/${name})
endforeach()
add_custom_target(molecube_python_files ALL DEPENDS ${copied})
add_dependencies(_molecube molecube_python_files)

# Installed where Debian's python3 finds it under /usr (the package
# python3-molecube, deploy/install.cmake) and /usr/local (a local install)
# alike: lib/python3.X/dist-packages.
set(molecube_python_version ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR})
set(molecube_python_version ${molecube_python_version} PARENT_SCOPE)
set(install_dir lib/python${molecube_python_version}/dist-packages/molecube)
install(TARGETS _molecube LIBRARY DESTINATION ${install_dir} COMPONENT python)
install(FILES ${package_sources} DESTINATION ${install_dir} COMPONENT python)

# The package's tests (python/tests, pytest), against the build tree's module
# and programs, in the default run.
if(MOLECUBE_TESTS)
  foreach(suite formats simulate run env examples)
    add_test(NAME python_${suite}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${suite}.py)
    set_tests_properties(python_${suite} PROPERTIES LABELS integration ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MOLECUBE_BIN_DIR=${PROJECT_BINARY_DIR}/bin;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
