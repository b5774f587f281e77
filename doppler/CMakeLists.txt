# doppler: binning, peak detection and the peak-gradient v_D / v_R estimate. Pure computation.
add_library(doppler
  src/option_keys.cpp
  src/binning.cpp
  src/peaks.cpp
  src/peak_gradient.cpp
  src/tracks.cpp
  src/doa.cpp
  src/subbin_bias.cpp
  src/cfar.cpp
  src/interference.cpp
  src/compensation.cpp
  src/fmcw_doppler.cpp
  src/reflector_fit.cpp
  src/travel_direction.cpp
)
target_include_directories(doppler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(doppler PUBLIC radar_core)
radar_set_target_options(doppler)
# Its AddressSanitizer copy doppler_asan, linked only by the soak test (cmake/RadarAsan.cmake); keep last.
radar_asan_clone(doppler)
