# octo_run: sources from the configuration, the offline run with its progress line, the run report,
# --record.
add_library(octo_run
  src/frame_reader.cpp
  src/offline_run.cpp
  src/output_prefix.cpp
  src/progress.cpp
  src/recording.cpp
  src/report.cpp
  src/source_factory.cpp
  src/source_report.cpp
)
target_include_directories(octo_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(octo_run PUBLIC octo_viewer octo_pipeline octo_config octo_eval octo_export radar_sim radar_bag radar_link
  radar_usb PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(octo_run PRIVATE OMNI_VERSION="${PROJECT_VERSION}")
radar_set_target_options(octo_run)
radar_asan_clone(octo_run)
