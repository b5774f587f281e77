# octo_figures: the run figures (--figures, radar_plot) through gnuplot, and their data file.
add_library(octo_figures
  src/data.cpp
  src/gnuplot.cpp
  src/map.cpp
  src/plots.cpp
  src/raster.cpp
  src/recorder.cpp
  src/style.cpp
)
target_include_directories(octo_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(octo_figures PUBLIC octo_pipeline octo_config octo_map radar_core
  PRIVATE octo_export nlohmann_json::nlohmann_json)
radar_set_target_options(octo_figures)
radar_asan_clone(octo_figures)
