# radar_config: the YAML key engine. Reads maps strictly against the key tables each module
# declares beside its options (radar_io/core/option_keys.hpp); the application's configuration
# (octo_server/config) and the scene loader (sim) both read through it. radar_core + yaml-cpp.
add_library(radar_config
  src/key_error.cpp
  src/yaml_maps.cpp
  src/yaml_values.cpp
)
target_include_directories(radar_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radar_config PUBLIC radar_core yaml-cpp)
radar_set_target_options(radar_config)
radar_asan_clone(radar_config)
