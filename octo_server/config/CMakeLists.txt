# octo_config: the application's configuration (every module's options) from YAML and --set.
add_library(octo_config
  src/loader.cpp
)
target_include_directories(octo_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(octo_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../live/include)  # live/options.hpp
target_include_directories(octo_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../ros/include)
target_include_directories(octo_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../run/include)  # run/offline_options.hpp (plain C++)  # ros/options.hpp (plain C++)
target_link_libraries(octo_config PUBLIC radar_sim radar_usb radar_bag radar_link radar_signal doppler cone_projection
  octo_map octo_pipeline radar_config)
radar_set_target_options(octo_config)
radar_asan_clone(octo_config)
