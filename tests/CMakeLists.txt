# Tests mirror the libraries: tests/<library folder>/ holds the tests of that library, built into
# one binary test_<library> that links only that library (plus GoogleTest and header-only helpers),
# so building the tests checks the layering. A library test that needs input from another source
# (signals the simulator renders, a recorded bag) sits in a second binary named
# test_<library>_with_sources, which links just those sources besides. tests/e2e/ runs the
# programs as processes; tests/support/ holds the shared helpers; tests/data/ the fixtures.
include(GoogleTest)

# radar_add_test(NAME SOURCES... LIBS libs... [LAUNCHER prog] [PROGRAMS targets...] [LABELS labels...]
#                [PROPERTIES ...]): one GoogleTest binary registered with CTest; LAUNCHER runs it (listing and every
# test) through a wrapper such as umockdev-wrapper; PROGRAMS are built first because the tests run them; LABELS go
# on every test (ctest -L); PROPERTIES are further CTest properties of every test.
function(radar_add_test name)
  cmake_parse_arguments(T "" "LAUNCHER" "SOURCES;LIBS;PROGRAMS;LABELS;PROPERTIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" OMNI_BINARY_DIR="${PROJECT_BINARY_DIR}" OMNI_VERSION="${PROJECT_VERSION}")
  radar_set_target_options(${name})
  if(T_LAUNCHER)
    set_target_properties(${name} PROPERTIES CROSSCOMPILING_EMULATOR "${T_LAUNCHER}")
  endif()
  if(T_PROGRAMS)
    add_dependencies(${name} ${T_PROGRAMS})
  endif()
  if(T_LABELS)
    list(APPEND T_PROPERTIES LABELS "${T_LABELS}")
  endif()
  if(T_PROPERTIES)
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60 PROPERTIES ${T_PROPERTIES})
  else()
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

find_package(PkgConfig REQUIRED)
find_package(PNG REQUIRED)  # the figure and overlay tests decode the PNGs they check
pkg_check_modules(UMOCKDEV REQUIRED IMPORTED_TARGET umockdev-1.0)
find_program(UMOCKDEV_WRAPPER umockdev-wrapper REQUIRED)
# The RIC60A kit emulated on a umockdev USB bus (tests/support/usb_kit/); the binaries that use it
# run under umockdev-wrapper (its preload library), which CTest starts.
set(USB_KIT support/usb_kit/kit_model.cpp support/usb_kit/synth_sweep.cpp support/usb_kit/umockdev_kit.cpp
            support/usb_kit/umockdev_usbdevfs.cpp)

# radar_io
radar_add_test(test_radar_core SOURCES radar_io/core/test_mileage.cpp LIBS radar_core)
radar_add_test(test_radar_config SOURCES radar_io/config/test_config_engine.cpp LIBS radar_config)
radar_add_test(test_radar_signal SOURCES radar_io/signal/test_echo_decoder.cpp LIBS radar_signal)
radar_add_test(test_radar_signal_simd  # every SIMD path of the fast transform against the portable one
  SOURCES radar_io/signal/test_simd_paths.cpp LIBS radar_signal radar_sim doppler)
target_include_directories(test_radar_signal_simd PRIVATE ${PROJECT_SOURCE_DIR}/radar_io/signal/src)
radar_add_test(test_radar_signal_with_sources  # both range transforms on simulated echoes, peaks by doppler's fit
  SOURCES radar_io/signal/test_range_fft.cpp
  LIBS radar_signal radar_sim doppler)
radar_add_test(test_radar_link
  SOURCES radar_io/link/test_tcp_wire.cpp radar_io/link/test_pose_input.cpp
  LIBS radar_link)
radar_add_test(test_radar_link_with_sources  # a simulated scene and a bag streamed over the link
  SOURCES radar_io/link/test_tcp_source.cpp
  LIBS radar_link radar_sim radar_bag)
radar_add_test(test_radar_usb
  SOURCES radar_io/usb/test_usb_protocol.cpp radar_io/usb/test_usb_stream.cpp
  LIBS radar_usb)
radar_add_test(test_radar_usb_kit  # the usb source against the emulated kit
  SOURCES radar_io/usb/test_usb_umockdev.cpp radar_io/usb/test_usb_hotplug.cpp ${USB_KIT}
  LIBS radar_usb PkgConfig::UMOCKDEV
  LAUNCHER ${UMOCKDEV_WRAPPER})
# Test bags come from tests/support/make_test_bag.py on Debian's python3-rosbag.
radar_add_test(test_radar_bag
  SOURCES radar_io/bag/test_bag_io.cpp radar_io/bag/test_bag_fuzz_regressions.cpp support/bag_test_support.cpp
  LIBS radar_bag nlohmann_json::nlohmann_json)
radar_add_test(test_radar_bag_with_sources  # the poses of a recording as the Doppler binner sees them
  SOURCES radar_io/bag/test_bag_poses.cpp
  LIBS radar_bag doppler)

# the simulator: scenes, trajectories, profile and raw rendering (with both range transforms
# checked against each other on its echoes), 3D scenes, several radars on one body
radar_add_test(test_radar_sim
  SOURCES sim/test_scene.cpp sim/test_trajectory.cpp sim/test_simulator.cpp sim/test_sim3d.cpp
          sim/test_sim3d_echo.cpp sim/test_sim3d_rig.cpp
  LIBS radar_sim)
radar_add_test(test_radar_sim_with_sources  # the raw-level simulator read back through peaks fitted by doppler
  SOURCES sim/test_raw_sim.cpp
  LIBS radar_sim doppler)

# the algorithm stages
radar_add_test(test_doppler
  SOURCES doppler/test_binning.cpp doppler/test_peak_gradient.cpp doppler/test_doa.cpp doppler/test_cfar.cpp
          doppler/test_compensation.cpp doppler/test_reflector_fit.cpp doppler/test_travel_direction.cpp
  LIBS doppler)
radar_add_test(test_doppler_with_sources  # peaks and direct FMCW Doppler on simulated echoes
  SOURCES doppler/test_peaks.cpp doppler/test_fmcw_doppler.cpp
  LIBS doppler radar_sim)
radar_add_test(test_cone_projection
  SOURCES cone_projection/test_side2d.cpp cone_projection/test_sample_split.cpp cone_projection/test_side_choice.cpp
          cone_projection/test_ring3d.cpp cone_projection/test_two_sensor.cpp cone_projection/test_circle_meeting.cpp
          cone_projection/test_free_space.cpp cone_projection/test_forward2d.cpp cone_projection/test_track_fusion.cpp cone_projection/test_track_wall.cpp cone_projection/test_track_side.cpp
          cone_projection/test_pass_alignment.cpp cone_projection/test_odometry_walk.cpp
  LIBS cone_projection)

# octo_server
radar_add_test(test_octo_map SOURCES octo_server/map/test_slice.cpp octo_server/map/test_map_options.cpp
  octo_server/map/test_miss_batch.cpp octo_server/map/test_free_region.cpp LIBS octo_map)
radar_add_test(test_octo_export
  SOURCES octo_server/export/test_exports.cpp octo_server/export/test_hit_views.cpp
          octo_server/export/test_map_resume_fuzz.cpp
  LIBS octo_export ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} yaml-cpp)
radar_add_test(test_octo_eval SOURCES octo_server/eval/test_quality.cpp LIBS octo_eval)
radar_add_test(test_octo_eval_with_sources  # the lidar comparison on the /map of recorded bags
  SOURCES octo_server/eval/test_lidar_compare.cpp support/bag_test_support.cpp
  LIBS octo_eval radar_bag nlohmann_json::nlohmann_json)
radar_add_test(test_octo_config SOURCES octo_server/config/test_config.cpp LIBS octo_config)
# the run library maps whole simulated scenes in process: every geometry, raw and profile level
radar_add_test(test_octo_run
  SOURCES octo_server/run/test_progress.cpp octo_server/run/test_dynamic_interference.cpp
          octo_server/run/test_sim3d_scenes.cpp octo_server/run/test_end_to_end.cpp
          octo_server/run/test_raw_end_to_end.cpp octo_server/run/test_geometry_scenes.cpp
          octo_server/run/test_forward_tracks.cpp
          octo_server/run/test_kissfft_binding.cpp octo_server/run/test_frame_reader.cpp
  LIBS octo_run yaml-cpp ${CMAKE_DL_LIBS})
radar_add_test(test_octo_figures SOURCES octo_server/figures/test_figure_data.cpp LIBS octo_figures PNG::PNG)
radar_add_test(test_octo_figures_with_sources  # the figures of mapped scenes, checked pixel by pixel
  SOURCES octo_server/figures/test_figures.cpp
  LIBS octo_figures octo_run PNG::PNG)
radar_add_test(test_octo_live
  SOURCES octo_server/live/test_live.cpp octo_server/live/test_live_persist.cpp octo_server/live/test_live_http.cpp
          octo_server/live/test_live_viewer.cpp octo_server/live/test_live_access.cpp
          octo_server/live/test_live_limits.cpp
  LIBS octo_live PkgConfig::HTTPLIB nlohmann_json::nlohmann_json PNG::PNG)
radar_add_test(test_octo_viewer SOURCES octo_server/viewer/test_viewer.cpp LIBS octo_viewer octo_export PNG::PNG)

# bench: the random-scene quality benchmark's floors on a few fixed seeds (issue 17)
radar_add_test(test_radar_quality SOURCES bench/test_radar_quality.cpp LIBS radar_quality_score)

# e2e: the programs as processes
radar_add_test(test_e2e
  SOURCES e2e/test_server_cli.cpp e2e/test_figures_cli.cpp e2e/test_bag_mapping.cpp
          e2e/test_live_e2e.cpp e2e/test_calibrate.cpp e2e/test_viewer_cli.cpp support/bag_test_support.cpp
  LIBS octo_run octo_figures PkgConfig::HTTPLIB nlohmann_json::nlohmann_json PNG::PNG yaml-cpp
  PROGRAMS octo_server radar_plot radar_emulator radar_calibrate radar_bench radar_quality)
# --source ros against a real master (rosmaster, rosbag play, rosservice, rosnode; a rospy probe),
# CTest label "ros" (ctest -L ros runs them alone, -LE ros skips them).
radar_add_test(test_e2e_ros
  SOURCES e2e/test_ros_node.cpp
  LIBS octo_map octo_ros_io nlohmann_json::nlohmann_json
  PROPERTIES LABELS ros TIMEOUT 1800
  PROGRAMS octo_server)
# The kit as a ROS driver (--ros-publish-raw) recorded by rosbag record: label "ros", on the emulated kit.
radar_add_test(test_e2e_ros_usb
  SOURCES e2e/test_ros_usb.cpp ${USB_KIT}
  LIBS radar_bag radar_usb PkgConfig::UMOCKDEV nlohmann_json::nlohmann_json
  LAUNCHER ${UMOCKDEV_WRAPPER}
  PROPERTIES LABELS ros TIMEOUT 900
  PROGRAMS octo_server)
radar_add_test(test_e2e_usb  # octo_server on the emulated kit, in process and as a command
  SOURCES e2e/test_usb_server.cpp e2e/test_usb_command.cpp ${USB_KIT}
  LIBS octo_run PkgConfig::UMOCKDEV nlohmann_json::nlohmann_json
  LAUNCHER ${UMOCKDEV_WRAPPER}
  PROGRAMS octo_server)

# The viewer in Debian's chromium (headless) and firefox-esr (on Xvfb), one CTest test each (label "browser"):
# tests/browser/viewer_check.mjs drives them with
# puppeteer-core from octo_server/viewer/node_modules (scripts/setup: npm ci).
radar_add_test(test_e2e_browser
  SOURCES e2e/test_viewer_browser.cpp
  LIBS octo_run PkgConfig::HTTPLIB nlohmann_json::nlohmann_json PNG::PNG
  PROGRAMS octo_server radar_emulator
  LABELS browser)
target_compile_definitions(test_e2e_browser PRIVATE NODE_EXECUTABLE="${NODE_EXECUTABLE}")

# The soak: the same sources built with AddressSanitizer and UndefinedBehaviorSanitizer (the *_asan
# library copies, cmake/RadarAsan.cmake; UB aborts), about a minute of faults over loopback; label
# "soak" (ctest -L soak runs it alone, -LE soak skips it).
# Off by default: the sanitizer copies double the build on a 2-core machine (-DRADAR_SOAK=ON).
option(RADAR_SOAK "Build the AddressSanitizer + UBSan soak test of the live server" OFF)
if(RADAR_SOAK)
  add_executable(test_live_soak e2e/test_live_soak.cpp)
  target_link_libraries(test_live_soak PRIVATE octo_live_asan PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
                                               GTest::gtest_main)
  target_include_directories(test_live_soak PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_live_soak PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(test_live_soak PRIVATE ${RADAR_SOAK_SANITIZE_FLAGS} -fno-omit-frame-pointer)
  radar_set_target_options(test_live_soak)
  gtest_discover_tests(test_live_soak WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS soak TIMEOUT 900 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()

# The libFuzzer harnesses (tests/fuzz) are built in a clang build folder of their own
# (scripts/fuzz --build); given that folder, CTest runs them here among the other tests (label
# "fuzz", a bounded number of executions each), scheduled on the same cores. scripts/test does.
set(RADAR_FUZZ_BUILD_DIR "" CACHE PATH "Build folder of the fuzz harnesses whose CTest runs join these tests")
if(RADAR_FUZZ_BUILD_DIR)
  get_filename_component(fuzz_dir "${RADAR_FUZZ_BUILD_DIR}" ABSOLUTE BASE_DIR "${PROJECT_SOURCE_DIR}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzz_tests.cmake "include(\"${fuzz_dir}/tests/fuzz/CTestTestfile.cmake\" OPTIONAL)\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/fuzz_tests.cmake)
endif()

# The live server under load (bench/http_load.cpp), briefly: 50 clients while a 10x stream maps;
# every answer complete and valid and the stream mapped to its end (label "load"). Its rates and
# latencies are figures, printed, never checked: `radar_http_load` alone runs the full 60 s.
add_test(NAME http_load_check COMMAND radar_http_load --clients 50 --seconds 4 --check)
set_tests_properties(http_load_check PROPERTIES LABELS load TIMEOUT 900)
