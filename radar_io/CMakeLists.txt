# radar_io: sources of frames (simulator, packed-echo decoding, ROS bags, USB kit, tcp: link) and scene truth.
add_library(radar_io
  src/ground_truth.cpp
  src/materials.cpp
  src/yaml_fields.cpp
  src/scene_loader.cpp
  src/trajectory.cpp
  src/echo_model.cpp
  src/occlusion.cpp
  src/profile_render.cpp
  src/odometry_drift.cpp
  src/truth_recorder.cpp
  src/sensor_rig.cpp
  src/sim_source.cpp
  # usb[:SERIAL]: the RIC60A kit over libusb-1.0 (usb_*.hpp)
  src/usb_protocol.cpp
  src/usb_ric_config.cpp
  src/usb_vco.cpp
  src/usb_stream.cpp
  src/usb_echo.cpp
  src/usb_libusb.cpp
  src/usb_kit.cpp
  src/usb_source.cpp
  src/usb_feed.cpp
  # tcp:HOST:PORT and the pose input: wire format, sockets, pose matching (tcp_*.hpp, pose_*.hpp)
  src/tcp_wire.cpp
  src/tcp_decoder.cpp
  src/tcp_socket.cpp
  src/tcp_source.cpp
  src/pose_stream.cpp
  src/pose_lines.cpp
  src/pose_input.cpp
  src/sweep_feed.cpp
  src/posed_source.cpp
  src/tcp_streamer.cpp
  # the raw signal chain: packed echoes -> range profiles, and the raw-level simulator
  src/echo_decoder.cpp
  src/range_fft_full.cpp
  src/bit_decimator.cpp
  src/range_fft_fast.cpp
  src/range_processor.cpp
  src/raw_sim.cpp
)
target_include_directories(radar_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radar_io PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
target_link_libraries(radar_io PRIVATE PkgConfig::LIBUSB)
find_package(ZLIB REQUIRED)  # CRC-32 of the tcp: wire format
find_package(Threads REQUIRED)  # the pose input's reader thread
target_link_libraries(radar_io PRIVATE ZLIB::ZLIB PUBLIC Threads::Threads)
find_package(kissfft CONFIG REQUIRED COMPONENTS SHARED float)  # range FFTs (BSD-3-Clause)
target_link_libraries(radar_io PRIVATE kissfft::kissfft)
radar_set_target_options(radar_io)

# radar_io_ros: the ROS 1 bag adapter on Debian's rosbag_storage (bag_reader.hpp, bag_writer.hpp).
# Its units include ROS headers, which compile only as C++17 (see cmake/RosbagStorage.cmake);
# its public headers are plain C++. radar_io links it, so every user of radar_io can read bags.
include(RosbagStorage)
add_library(radar_io_ros STATIC
  src/ros/bag_codec.cpp
  src/ros/bag_scan.cpp
  src/ros/bag_reader.cpp
  src/ros/bag_writer.cpp
)
target_include_directories(radar_io_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radar_io_ros PUBLIC Eigen3::Eigen PRIVATE omni_rosbag)
set_target_properties(radar_io_ros PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
# radar_set_target_options() would ask for C++20; the same warnings, set here.
target_compile_options(radar_io_ros PRIVATE -Wall -Wextra -Wconversion -Wno-sign-conversion)
target_link_libraries(radar_io PUBLIC radar_io_ros)
# bag:FILE.bag on top of it (C++20): pose tracks and filters, the BagSource.
target_sources(radar_io PRIVATE
  src/pose_track.cpp
  src/pose_filter.cpp
  src/bag_poses.cpp
  src/bag_source.cpp
  src/bag_source_report.cpp
)
# Its AddressSanitizer copy radar_io_asan, linked only by the soak test (cmake/RadarAsan.cmake); keep last.
radar_asan_clone(radar_io)
