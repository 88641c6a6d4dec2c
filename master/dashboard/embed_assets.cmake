# Writes OUTPUT: master/dashboard/assets/* as DashboardAssets()
# (dashboard_assets.h), one raw string literal per file.
#   cmake -DASSET_DIR=... -DOUTPUT=... -P embed_assets.cmake
set(assets
  "index.html|/|text/html"
  "dashboard.js|/dashboard.js|application/javascript"
  "dashboard.css|/dashboard.css|text/css")
set(body "// Generated from master/dashboard/assets/ by embed_assets.cmake: do not edit.\n")
string(APPEND body "#include \"master/dashboard/dashboard_assets.h\"\n\nnamespace molecube {\n\n")
string(APPEND body "namespace {\nconstexpr DashboardAsset kAssets[] = {\n")
foreach(entry IN LISTS assets)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 file)
  list(GET parts 1 path)
  list(GET parts 2 type)
  file(READ "${ASSET_DIR}/${file}" content)
  string(FIND "${content}" ")molecube_asset\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${file} contains the raw string's delimiter")
  endif()
  string(APPEND body "    {\"${path}\", \"${type}\", R\"molecube_asset(${content})molecube_asset\"},\n")
endforeach()
string(APPEND body "};\n}  // namespace\n\n")
string(APPEND body "std::span<const DashboardAsset> DashboardAssets() {\n  return kAssets;\n}\n\n}  // namespace molecube\n")
file(WRITE "${OUTPUT}.new" "${body}")
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different "${OUTPUT}.new" "${OUTPUT}")
file(REMOVE "${OUTPUT}.new")
