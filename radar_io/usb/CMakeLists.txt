# radar_usb: usb[:SERIAL], the RIC60A kit's FT232H driven directly with libusb-1.0.
add_library(radar_usb
  src/option_keys.cpp
  src/echo.cpp
  src/feed.cpp
  src/kit.cpp
  src/libusb_transport.cpp
  src/protocol.cpp
  src/ric_config.cpp
  src/source.cpp
  src/stream.cpp
  src/vco.cpp
)
target_include_directories(radar_usb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
target_link_libraries(radar_usb PUBLIC radar_signal radar_core PRIVATE PkgConfig::LIBUSB)
radar_set_target_options(radar_usb)
radar_asan_clone(radar_usb)
