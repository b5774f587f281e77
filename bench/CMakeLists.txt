# radar_bench: speed figures, one key=value per line (bench_figures.hpp lists how to add one).
# The raw chain and geometry figures need only the stages; bag_realtime_factor maps a recorded
# bag through the whole pipeline; the live figures run the live server's mapping path.
add_executable(radar_bench radar_bench.cpp raw_chain_figures.cpp geometry_figures.cpp bag_figures.cpp
  mapping_figures.cpp live_figures.cpp)
target_link_libraries(radar_bench PRIVATE radar_sim radar_signal radar_link cone_projection octo_run octo_live)
target_compile_definitions(radar_bench PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" OMNI_VERSION="${PROJECT_VERSION}")
radar_set_target_options(radar_bench)

# radar_http_load: the live server under 50 HTTP clients while a 10x stream maps (figures; --check
# makes invalid answers an error, which the CTest `load` label runs briefly).
add_executable(radar_http_load http_load.cpp)
target_link_libraries(radar_http_load PRIVATE radar_link octo_run octo_live PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
target_compile_definitions(radar_http_load PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
radar_set_target_options(radar_http_load)

# radar_quality: the random-scene quality benchmark (issue 17); its scoring is a library so that
# tests/bench/test_radar_quality.cpp asserts floors on a few fixed seeds.
add_library(radar_quality_score quality/layout_score.cpp)
target_include_directories(radar_quality_score PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(radar_quality_score PUBLIC radar_sim octo_run)
radar_set_target_options(radar_quality_score)
add_executable(radar_quality radar_quality.cpp)
target_link_libraries(radar_quality PRIVATE radar_quality_score)
target_compile_definitions(radar_quality PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" OMNI_VERSION="${PROJECT_VERSION}")
radar_set_target_options(radar_quality)
