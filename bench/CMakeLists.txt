# radar_bench: speed figures, one key=value per line (bench_figures.hpp lists how to add one).
add_executable(radar_bench radar_bench.cpp raw_chain_figures.cpp geometry_figures.cpp)
target_link_libraries(radar_bench PRIVATE radar_io cone_projection)
radar_set_target_options(radar_bench)
# bag_realtime_factor maps a recorded bag through the whole pipeline (octo_server_lib).
target_sources(radar_bench PRIVATE bag_figures.cpp)
target_link_libraries(radar_bench PRIVATE octo_server_lib)
target_compile_definitions(radar_bench PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# live_latency_p50_ms, live_latency_p99_ms, live_max_sweeps_per_s: the live server's mapping path.
target_sources(radar_bench PRIVATE live_figures.cpp)
