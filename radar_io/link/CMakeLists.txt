# radar_link: the tcp: radar link (wire format, TCP and UDP sockets, the source and the streamer)
# and the pose input a live source is posed by.
add_library(radar_link
  src/pose_input.cpp
  src/posed_source.cpp
  src/socket.cpp
  src/streamer.cpp
  src/tcp_source.cpp
  src/wire.cpp
  src/wire_decoder.cpp
)
target_include_directories(radar_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(ZLIB REQUIRED)  # CRC-32 of the wire format
target_link_libraries(radar_link PUBLIC radar_pose radar_core PRIVATE ZLIB::ZLIB)
radar_set_target_options(radar_link)
radar_asan_clone(radar_link)
