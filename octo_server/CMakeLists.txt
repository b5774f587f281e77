# octo_server: configuration, the OctoMap/PCL edge (map, exports, quality) and the command line.
add_library(octo_server_lib
  src/atomic_file.cpp
  src/radar_map.cpp
  src/slice.cpp
  src/exports.cpp
  src/quality.cpp
  src/nearest_points.cpp
  src/observed_region.cpp
  src/config_loader.cpp
  src/pipeline.cpp
  src/source_factory.cpp
  src/run_report.cpp
  src/progress.cpp
  src/offline_run.cpp
)
target_include_directories(octo_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${PCL_INCLUDE_DIRS})
target_link_libraries(octo_server_lib
  PUBLIC cone_projection ${OCTOMAP_LIBRARIES}
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})
target_include_directories(octo_server_lib SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(octo_server_lib PRIVATE OMNI_VERSION="${PROJECT_VERSION}")
radar_set_target_options(octo_server_lib)

add_executable(octo_server src/main.cpp)
target_link_libraries(octo_server PRIVATE octo_server_lib CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(octo_server PRIVATE OMNI_VERSION="${PROJECT_VERSION}")
radar_set_target_options(octo_server)
