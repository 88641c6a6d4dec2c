# viewer: 3D replay of a creature (legacy OpenGL through freeglut), in a
# window or headless into PNG frames and animations. Draws what
# worker/sim/replay records, and reads run dirs through master/store's
# read-only run_creatures.h.

if(MOLECUBE_VIEWER)
  find_package(OpenGL REQUIRED)  # libgl-dev (via freeglut3-dev)
  find_package(GLUT REQUIRED)    # freeglut3-dev
  find_package(PNG REQUIRED)     # libpng-dev
  add_library(molecube_viewer STATIC camera.cc image_output.cc renderer.cc)
  target_link_libraries(molecube_viewer PUBLIC molecube_sim GLUT::GLUT OpenGL::GL OpenGL::GLU
                                               PNG::PNG)

  # molecube-view's work, a library under its command line (view_main.cc).
  add_library(molecube_view_command STATIC view_command.cc)
  target_link_libraries(molecube_view_command PUBLIC molecube_viewer molecube_store
                                              PRIVATE CLI11::CLI11)
  add_executable(molecube-view view_main.cc)
  target_link_libraries(molecube-view PRIVATE molecube_view_command CLI11::CLI11)
endif()
