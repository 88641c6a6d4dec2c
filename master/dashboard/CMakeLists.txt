# dashboard: the HTTP server of `molecube-master --http` and `serve`, its
# JSON API over run dirs, and the page (assets/, compiled in).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # libcpp-httplib-dev

set(asset_dir ${CMAKE_CURRENT_SOURCE_DIR}/assets)
set(assets ${asset_dir}/index.html ${asset_dir}/dashboard.js ${asset_dir}/dashboard.css)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cc
  COMMAND ${CMAKE_COMMAND} -DASSET_DIR=${asset_dir}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cc
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${assets} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the dashboard's page")

add_library(molecube_dashboard STATIC
  dashboard_server.cc
  dashboard_urls.cc
  live_status.cc
  replay_cache.cc
  run_json.cc
  ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cc
)
target_link_libraries(molecube_dashboard PUBLIC molecube_store molecube_dispatch PkgConfig::HTTPLIB)
