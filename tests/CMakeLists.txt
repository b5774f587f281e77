include(GoogleTest)

# radar_add_test(NAME SOURCES... LIBS libs... [LAUNCHER prog]): one GoogleTest binary registered
# with CTest; LAUNCHER runs it (listing and every test) through a wrapper such as umockdev-wrapper.
function(radar_add_test name)
  cmake_parse_arguments(T "" "LAUNCHER" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" OMNI_BINARY_DIR="${PROJECT_BINARY_DIR}")
  radar_set_target_options(${name})
  if(T_LAUNCHER)
    set_target_properties(${name} PROPERTIES CROSSCOMPILING_EMULATOR "${T_LAUNCHER}")
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

radar_add_test(test_radar_io
  SOURCES test_scene.cpp test_trajectory.cpp test_simulator.cpp
  LIBS radar_io)
radar_add_test(test_doppler
  SOURCES test_peaks.cpp test_binning.cpp test_peak_gradient.cpp test_doa.cpp test_cfar.cpp test_compensation.cpp
  LIBS doppler)
radar_add_test(test_cone_projection
  SOURCES test_side2d.cpp test_sample_split.cpp test_side_choice.cpp
  LIBS cone_projection)
radar_add_test(test_cone_geometry
  SOURCES test_ring3d.cpp test_two_sensor.cpp test_circle_meeting.cpp test_free_space.cpp test_forward2d.cpp
  LIBS cone_projection)
radar_add_test(test_octo_server
  SOURCES test_config.cpp test_exports.cpp test_slice.cpp test_quality.cpp test_hit_views.cpp
  LIBS octo_server_lib ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} yaml-cpp nlohmann_json::nlohmann_json)
radar_add_test(test_end_to_end
  SOURCES test_end_to_end.cpp
  LIBS octo_server_lib)
# Run figures and progress line; libpng decodes the figures the tests check pixel by pixel.
find_package(PNG REQUIRED)
radar_add_test(test_figures
  SOURCES test_figures.cpp test_figure_data.cpp test_progress.cpp
  LIBS octo_server_lib PNG::PNG)
add_dependencies(test_figures octo_server radar_plot)  # the command-line tests run both
# The usb source: pure protocol tests, then the kit emulated on a umockdev USB bus (tests/usb/),
# which needs umockdev's preload library: CTest starts that binary through umockdev-wrapper.
radar_add_test(test_usb_protocol
  SOURCES test_usb_protocol.cpp test_usb_stream.cpp
  LIBS radar_io)
find_package(PkgConfig REQUIRED)
pkg_check_modules(UMOCKDEV REQUIRED IMPORTED_TARGET umockdev-1.0)
find_program(UMOCKDEV_WRAPPER umockdev-wrapper REQUIRED)
radar_add_test(test_usb_umockdev
  SOURCES test_usb_umockdev.cpp test_usb_hotplug.cpp test_usb_server.cpp test_usb_command.cpp
          usb/kit_model.cpp usb/synth_sweep.cpp usb/umockdev_kit.cpp usb/umockdev_usbdevfs.cpp
  LIBS octo_server_lib PkgConfig::UMOCKDEV nlohmann_json::nlohmann_json
  LAUNCHER ${UMOCKDEV_WRAPPER})
target_include_directories(test_usb_umockdev PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(test_usb_umockdev octo_server)  # UsbCommand runs the command on the emulated kit
# The raw signal chain: packed echoes -> range profiles (fast and reference), the raw-level
# simulator, direct FMCW Doppler.
radar_add_test(test_raw_chain
  SOURCES test_echo_decoder.cpp test_range_fft.cpp test_raw_sim.cpp test_fmcw_doppler.cpp
  LIBS doppler)
# ROS bags: reading (indexed, scanned, cut short), writing, the poses of a recording, the bag
# source. Test bags come from tests/make_test_bag.py on Debian's python3-rosbag.
radar_add_test(test_bag
  SOURCES test_bag_poses.cpp test_bag_io.cpp bag_test_support.cpp
  LIBS doppler nlohmann_json::nlohmann_json)
radar_add_test(test_doppler_scenes
  SOURCES test_dynamic_interference.cpp test_calibrate.cpp
  LIBS octo_server_lib yaml-cpp)
add_dependencies(test_doppler_scenes radar_calibrate)  # RadarCalibrate runs it
# The 3D simulator: climbing trajectories, elevation, three receivers, several radars on one
# body, 3D ground truth, backward compatibility, and the drone demo scenes and configs.
radar_add_test(test_sim3d
  SOURCES test_sim3d.cpp test_sim3d_echo.cpp test_sim3d_rig.cpp test_sim3d_scenes.cpp
  LIBS radar_io octo_server_lib)
find_package(PNG REQUIRED)  # the overlay test reads the PNG back
radar_add_test(test_bag_mapping
  SOURCES test_bag_mapping.cpp test_lidar_compare.cpp bag_test_support.cpp
  LIBS octo_server_lib nlohmann_json::nlohmann_json PNG::PNG)
add_dependencies(test_bag_mapping octo_server)  # the command-line cases run it
# The live server: tcp: wire format, sockets, pose input and matching (radar_io); the queue,
# mapper, saves and HTTP API in process; the emulator and octo_server --http as processes.
radar_add_test(test_tcp
  SOURCES test_tcp_wire.cpp test_tcp_source.cpp test_pose_input.cpp
  LIBS radar_io)
radar_add_test(test_live
  SOURCES test_live.cpp test_live_persist.cpp test_live_http.cpp
  LIBS octo_server_lib PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
radar_add_test(test_live_e2e
  SOURCES test_live_e2e.cpp
  LIBS octo_server_lib PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
add_dependencies(test_live_e2e octo_server radar_emulator)  # it runs both
# The soak: the same sources built with AddressSanitizer (the *_asan library copies), about a
# minute of faults over loopback; label "soak" (ctest -L soak runs it alone, -LE soak skips it).
# Off by default: the ASan copies double the build on a 2-core machine (-DRADAR_SOAK=ON).
option(RADAR_SOAK "Build the AddressSanitizer soak test of the live server" OFF)
if(RADAR_SOAK)
  add_executable(test_live_soak test_live_soak.cpp)
  target_link_libraries(test_live_soak PRIVATE octo_server_lib_asan PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
                                               GTest::gtest_main)
  target_compile_definitions(test_live_soak PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(test_live_soak PRIVATE -fsanitize=address -fno-omit-frame-pointer)
  radar_set_target_options(test_live_soak)
  gtest_discover_tests(test_live_soak WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS soak TIMEOUT 900 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0")
endif()
radar_add_test(test_raw_end_to_end
  SOURCES test_raw_end_to_end.cpp
  LIBS octo_server_lib)
# Every geometry on its shipped scene: forward2d sides, ring3d, two-sensor, free space on/off.
radar_add_test(test_geometry_scenes
  SOURCES test_geometry_scenes.cpp test_forward_tracks.cpp
  LIBS octo_server_lib)
