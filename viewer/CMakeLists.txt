# viewer: 3D replay of a creature (legacy OpenGL through freeglut), in a
# window or headless into PNG frames and animations. Drives worker/sim and
# reads master/store.
#
# The replay itself (the recorded simulation, the parts' meshes, its JSON for
# the dashboard's browser view) needs no OpenGL: molecube-sim links it too,
# so it is built also without the viewer (MOLECUBE_VIEWER=OFF).
add_library(molecube_replay STATIC recording.cc replay_json.cc scene.cc upright_frame.cc)
target_link_libraries(molecube_replay PUBLIC molecube_sim nlohmann_json::nlohmann_json)

if(MOLECUBE_VIEWER)
  find_package(OpenGL REQUIRED)  # libgl-dev (via freeglut3-dev)
  find_package(GLUT REQUIRED)    # freeglut3-dev
  find_package(PNG REQUIRED)     # libpng-dev
  add_library(molecube_viewer STATIC camera.cc image_output.cc renderer.cc)
  target_link_libraries(molecube_viewer PUBLIC molecube_replay GLUT::GLUT OpenGL::GL OpenGL::GLU
                                               PNG::PNG)

  add_executable(molecube-view view_main.cc)
  target_link_libraries(molecube-view PRIVATE molecube_viewer molecube_store CLI11::CLI11)
endif()
