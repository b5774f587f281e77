# octo_live_parse: the HTTP API's query and body reading, without server or map (fuzzed alone).
add_library(octo_live_parse src/http_parse.cpp)
target_include_directories(octo_live_parse PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(octo_live_parse PUBLIC radar_core nlohmann_json::nlohmann_json)
radar_set_target_options(octo_live_parse)
radar_asan_clone(octo_live_parse)

# octo_live: the live server (--http): threads, queue, the shared map, saves, the HTTP API.
add_library(octo_live
  src/event_hub.cpp
  src/export_cache.cpp
  src/http.cpp
  src/http_access.cpp
  src/http_server.cpp
  src/http_routes.cpp
  src/live_page.cpp
  src/map.cpp
  src/mapper.cpp
  src/meters.cpp
  src/queue.cpp
  src/run.cpp
  src/saver.cpp
  src/status.cpp
)
target_include_directories(octo_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(PkgConfig REQUIRED)
# Debian's cpp-httplib (libcpp-httplib-dev) comes with a pkg-config file and a shared library.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
target_link_libraries(octo_live PUBLIC octo_live_parse octo_run octo_viewer octo_pipeline octo_export octo_eval octo_config
  PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
radar_set_target_options(octo_live)
radar_asan_clone(octo_live)
