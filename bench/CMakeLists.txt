# radar_bench: speed figures, one key=value per line (bench_figures.hpp lists how to add one).
# The raw chain and geometry figures need only the stages; bag_realtime_factor maps a recorded
# bag through the whole pipeline; the live figures run the live server's mapping path.
add_executable(radar_bench radar_bench.cpp raw_chain_figures.cpp geometry_figures.cpp bag_figures.cpp
  live_figures.cpp)
target_link_libraries(radar_bench PRIVATE radar_sim radar_signal radar_link cone_projection octo_run octo_live)
target_compile_definitions(radar_bench PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" OMNI_VERSION="${PROJECT_VERSION}")
radar_set_target_options(radar_bench)

# radar_http_load: the live server under 50 HTTP clients while a 10x stream maps (figures; --check
# makes invalid answers an error, which the CTest `load` label runs briefly).
add_executable(radar_http_load http_load.cpp)
target_link_libraries(radar_http_load PRIVATE radar_link octo_run octo_live PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
target_compile_definitions(radar_http_load PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
radar_set_target_options(radar_http_load)
