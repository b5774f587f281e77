# octo_server: configuration, the OctoMap/PCL edge (map, exports, quality) and the command line.
add_library(octo_server_lib
  src/atomic_file.cpp
  src/atomic_file_set.cpp
  src/radar_map.cpp
  src/slice.cpp
  src/exports.cpp
  src/export_set.cpp
  src/hit_views_file.cpp
  src/quality.cpp
  src/nearest_points.cpp
  src/observed_region.cpp
  src/config_loader.cpp
  src/pipeline.cpp
  src/source_factory.cpp
  src/run_report.cpp
  src/progress.cpp
  src/offline_run.cpp
  src/figure_raster.cpp
  src/figure_recorder.cpp
  src/figure_data.cpp
  src/figure_gnuplot.cpp
  src/figure_style.cpp
  src/figure_plots.cpp
  src/figure_map.cpp
  # the live server (--http): threads, queue, shared map, saves, HTTP API (live_*.hpp)
  src/map_resume.cpp
  src/live_queue.cpp
  src/live_meters.cpp
  src/live_map.cpp
  src/live_mapper.cpp
  src/live_saver.cpp
  src/live_status.cpp
  src/live_export_cache.cpp
  src/live_http_routes.cpp
  src/live_http.cpp
  src/live_run.cpp
)
target_include_directories(octo_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${PCL_INCLUDE_DIRS})
target_link_libraries(octo_server_lib
  PUBLIC cone_projection ${OCTOMAP_LIBRARIES}
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})
target_include_directories(octo_server_lib SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(octo_server_lib PRIVATE OMNI_VERSION="${PROJECT_VERSION}")
radar_set_target_options(octo_server_lib)
# Debian's cpp-httplib (libcpp-httplib-dev) comes with a pkg-config file and a shared library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
target_link_libraries(octo_server_lib PRIVATE PkgConfig::HTTPLIB)
# Bags: the source's counters and warnings in the report, the lidar comparison and its overlay
# PNG (libpng, a palette image: no text to render), --record.
find_package(PNG REQUIRED)
target_sources(octo_server_lib PRIVATE src/source_report.cpp src/lidar_compare.cpp src/lidar_overlay.cpp
  src/run_recording.cpp)
target_link_libraries(octo_server_lib PRIVATE PNG::PNG)

add_executable(octo_server src/main.cpp)
target_link_libraries(octo_server PRIVATE octo_server_lib CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(octo_server PRIVATE OMNI_VERSION="${PROJECT_VERSION}")
radar_set_target_options(octo_server)

# radar_plot PREFIX: redraws the run figures from PREFIX_figdata.cbor (written by --figures).
add_executable(radar_plot src/radar_plot.cpp)
target_link_libraries(radar_plot PRIVATE octo_server_lib CLI11::CLI11)
target_compile_definitions(radar_plot PRIVATE OMNI_VERSION="${PROJECT_VERSION}")
radar_set_target_options(radar_plot)

# radar_emulator --source URI --listen HOST:PORT [--speed X]: streams a source as a radar link.
add_executable(radar_emulator src/radar_emulator.cpp)
target_link_libraries(radar_emulator PRIVATE octo_server_lib CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(radar_emulator PRIVATE OMNI_VERSION="${PROJECT_VERSION}")
radar_set_target_options(radar_emulator)

add_executable(radar_calibrate src/radar_calibrate.cpp)
target_link_libraries(radar_calibrate PRIVATE octo_server_lib CLI11::CLI11)
radar_set_target_options(radar_calibrate)
# Its AddressSanitizer copy octo_server_lib_asan, linked only by the soak test (cmake/RadarAsan.cmake); keep last.
radar_asan_clone(octo_server_lib)
