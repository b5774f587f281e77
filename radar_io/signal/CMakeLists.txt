# radar_signal: packed one-bit echoes -> range profiles (decoding, bit decimation, the fast and the
# full range transform, the range processor).
add_library(radar_signal
  src/option_keys.cpp
  src/bit_decimator.cpp
  src/echo_decoder.cpp
  src/fast_kernels_portable.cpp
  src/simd_path.cpp
  src/range_fft_fast.cpp
  src/range_fft_full.cpp
  src/range_processor.cpp
)
# The fast transform's SIMD paths: their own translation units with their own flags, chosen at
# run time (radar_io/signal/simd_path.hpp); the rest of the library keeps the baseline flags.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  target_sources(radar_signal PRIVATE src/fast_kernels_sse42.cpp src/fast_kernels_avx2.cpp)
  set_source_files_properties(src/fast_kernels_sse42.cpp PROPERTIES COMPILE_OPTIONS "-msse4.2")
  set_source_files_properties(src/fast_kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  target_compile_definitions(radar_signal PRIVATE OMNI_HAVE_X86_KERNELS)
endif()
target_include_directories(radar_signal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(kissfft CONFIG REQUIRED COMPONENTS SHARED float)  # range FFTs (BSD-3-Clause)
target_link_libraries(radar_signal PUBLIC radar_core PRIVATE kissfft::kissfft)
# PCL's libpcl_common exports its own kiss_fft / kiss_fft_alloc. In a program that links both, the
# first library in the link line that defines them wins and the linker (--as-needed) may drop
# Debian's libkissfft-float altogether, so the range transform would silently run PCL's copy
# (results differ in the last bits). Every program that links radar_signal therefore names
# libkissfft-float first, before any library: its symbols are the ones bound at run time
# (tested by SignalLink.KissFftComesFromDebiansLibrary).
find_library(RADAR_KISSFFT_FLOAT_LIBRARY kissfft-float REQUIRED)
target_link_options(radar_signal INTERFACE "LINKER:--push-state,--no-as-needed,${RADAR_KISSFFT_FLOAT_LIBRARY},--pop-state")
radar_set_target_options(radar_signal)
radar_asan_clone(radar_signal)
