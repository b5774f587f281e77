include(GoogleTest)

# radar_add_test(NAME SOURCES... LIBS libs...): one GoogleTest binary registered with CTest.
function(radar_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" OMNI_BINARY_DIR="${PROJECT_BINARY_DIR}")
  radar_set_target_options(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

radar_add_test(test_radar_io
  SOURCES test_scene.cpp test_trajectory.cpp test_simulator.cpp
  LIBS radar_io)
radar_add_test(test_doppler
  SOURCES test_peaks.cpp test_binning.cpp test_peak_gradient.cpp
  LIBS doppler)
radar_add_test(test_cone_projection
  SOURCES test_side2d.cpp test_sample_split.cpp
  LIBS cone_projection)
radar_add_test(test_octo_server
  SOURCES test_config.cpp test_exports.cpp test_slice.cpp test_quality.cpp
  LIBS octo_server_lib ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} yaml-cpp nlohmann_json::nlohmann_json)
radar_add_test(test_end_to_end
  SOURCES test_end_to_end.cpp
  LIBS octo_server_lib)
