# What `cmake --install` puts where, and the two Debian packages CPack makes
# of it (docs/deploy.md, "Packages"):
#   molecube-evo         master, worker, molecube-sim, molecube-run-master,
#                        the experiments, examples, docs and the systemd unit
#   molecube-evo-viewer  molecube-view, which pulls in the OpenGL stack
#   python3-molecube     the Python package molecube (docs/python.md)
# The packages' Depends are computed by dpkg-shlibdeps from the binaries, so
# they name Debian's runtime libraries only (never a -dev package).
#   cmake --install build --prefix /usr/local
#   cpack --config build/CPackConfig.cmake -B build/packages

set(molecube_data_dir ${CMAKE_INSTALL_DATADIR}/molecube-evo)
set(molecube_doc_dir ${CMAKE_INSTALL_DATADIR}/doc/molecube-evo)  # the package's name

install(TARGETS molecube-master molecube-worker molecube-sim
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT server)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/deploy/run-master.sh
        DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME molecube-run-master COMPONENT server)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/experiments ${PROJECT_SOURCE_DIR}/examples
        DESTINATION ${molecube_data_dir} COMPONENT server)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${molecube_doc_dir} COMPONENT server)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${molecube_doc_dir} COMPONENT server)
# Under the prefix's lib/systemd/system: /usr/lib/systemd/system for the
# package, /usr/local/lib/systemd/system for a local install; systemd reads both.
install(FILES ${PROJECT_SOURCE_DIR}/deploy/systemd/molecube-worker@.service
        DESTINATION lib/systemd/system COMPONENT server)
if(MOLECUBE_VIEWER)
  install(TARGETS molecube-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT viewer)
endif()
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME molecube-evo)
set(CPACK_PACKAGE_VENDOR "molecube-evo")
set(CPACK_PACKAGE_CONTACT "molecube-evo developers <molecube-evo@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Evolution of virtual modular robots (molecubes) in Bullet")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL server)
if(MOLECUBE_VIEWER)
  list(APPEND CPACK_COMPONENTS_ALL viewer)
endif()
if(MOLECUBE_PYTHON)
  list(APPEND CPACK_COMPONENTS_ALL python)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # NAME_VERSION-REVISION_ARCH.deb
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)

set(CPACK_DEBIAN_SERVER_PACKAGE_NAME molecube-evo)
set(CPACK_COMPONENT_SERVER_DESCRIPTION "molecube-evo master, worker and molecube-sim
 A genetic algorithm evolves trees of molecube modules and their motion
 controllers; stateless workers simulate them in Bullet over ZeroMQ.")
# report draws its figures with gnuplot; the dashboard's page draws with
# Debian's Chart.js and three.js; the worker unit needs a system user.
set(CPACK_DEBIAN_SERVER_PACKAGE_RECOMMENDS "gnuplot-nox, libjs-chart.js, libjs-three")
set(CPACK_DEBIAN_SERVER_PACKAGE_DEPENDS passwd)
set(CPACK_DEBIAN_SERVER_PACKAGE_CONTROL_EXTRA ${PROJECT_SOURCE_DIR}/deploy/debian/postinst)

set(CPACK_DEBIAN_VIEWER_PACKAGE_NAME molecube-evo-viewer)
set(CPACK_COMPONENT_VIEWER_DESCRIPTION "molecube-evo viewer: 3D replay of evolved creatures
 molecube-view shows a creature or a run's best in a window, or renders
 it headless (under Xvfb) into PNG frames, a GIF or an MP4.")
set(CPACK_COMPONENT_VIEWER_DEPENDS server)
set(CPACK_DEBIAN_VIEWER_PACKAGE_RECOMMENDS "xvfb, xauth, imagemagick")

set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-molecube)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
set(CPACK_COMPONENT_PYTHON_DESCRIPTION "molecube-evo from Python: simulate creatures, read runs
 The module molecube evaluates creatures with molecube-evo's own simulator,
 reads and writes its genomes and configs, and reads runs as data frames.")
set(CPACK_COMPONENT_PYTHON_DEPENDS server)
set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "python3 (>= ${molecube_python_version}), python3 (<< ${molecube_python_version}.99), python3-numpy, python3-pandas")

include(CPack)
