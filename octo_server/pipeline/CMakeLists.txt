# octo_pipeline: frames -> range lines -> detections -> map evidence (MappingPipeline).
add_library(octo_pipeline
  src/pipeline.cpp
)
target_include_directories(octo_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(octo_pipeline PUBLIC cone_projection doppler octo_map)
radar_set_target_options(octo_pipeline)
radar_asan_clone(octo_pipeline)
