# octo_viewer: the browser viewer. web/ holds its HTML, CSS and JavaScript; esbuild (npm, pinned in
# package-lock.json, installed by scripts/setup with `npm ci`) bundles the JavaScript with three.js
# from node_modules into one script at build time, and embed_assets.cmake turns the page's files
# into a generated .cpp, so the binary serves the viewer and writes PREFIX.html with nothing fetched
# at run time. Also the viewer's data: the slice as PNG, the occupied voxels, the robot's path.
set(VIEWER_NODE_MODULES ${CMAKE_CURRENT_SOURCE_DIR}/node_modules)
find_program(NODE_EXECUTABLE node REQUIRED)
if(NOT EXISTS ${VIEWER_NODE_MODULES}/three/package.json OR NOT EXISTS ${VIEWER_NODE_MODULES}/.bin/esbuild)
  message(FATAL_ERROR "octo_server/viewer/node_modules is missing: run scripts/setup (npm ci in octo_server/viewer)")
endif()

set(VIEWER_WEB ${CMAKE_CURRENT_SOURCE_DIR}/web)
file(GLOB VIEWER_JS CONFIGURE_DEPENDS ${VIEWER_WEB}/*.js)
set(VIEWER_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${VIEWER_GEN}/viewer.js
  COMMAND ${VIEWER_NODE_MODULES}/.bin/esbuild ${VIEWER_WEB}/main.js --bundle --minify
          --format=iife --target=es2020 --legal-comments=none --log-level=warning --outfile=${VIEWER_GEN}/viewer.js
  DEPENDS ${VIEWER_JS} ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "Bundling the viewer's JavaScript with three.js (esbuild)"
  VERBATIM)
add_custom_command(
  OUTPUT ${VIEWER_GEN}/viewer_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${VIEWER_GEN}/viewer_assets.cpp
          -DFILES=${VIEWER_WEB}/index.html|${VIEWER_WEB}/viewer.css|${VIEWER_GEN}/viewer.js
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${VIEWER_WEB}/index.html ${VIEWER_WEB}/viewer.css ${VIEWER_GEN}/viewer.js
          ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the viewer's page in a generated .cpp"
  VERBATIM)

add_library(octo_viewer
  src/map_views.cpp
  src/page.cpp
  src/pose_path.cpp
  src/standalone.cpp
  ${VIEWER_GEN}/viewer_assets.cpp
)
target_include_directories(octo_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(PNG REQUIRED)
target_link_libraries(octo_viewer PUBLIC octo_map radar_core nlohmann_json::nlohmann_json PRIVATE octo_export PNG::PNG)
radar_set_target_options(octo_viewer)
radar_asan_clone(octo_viewer)
