cmake_minimum_required(VERSION 3.22)
project(omniradar_mapper VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(TargetOptions)
include(RadarAsan)  # AddressSanitizer copies of the libraries for the soak test
include(RadarFuzz)  # -DRADAR_FUZZ=ON: the libFuzzer build of the parsers (tests/fuzz)

# Third-party libraries, all from Debian (see README "Dependencies").
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(octomap REQUIRED)
# Debian's VTK (pulled in by PCL io) lists MPI::MPI_C in the link interface of VTK::mpi even
# when no MPI is installed; nothing here uses MPI, so an empty target satisfies the generator.
if(NOT TARGET MPI::MPI_C)
  add_library(MPI::MPI_C INTERFACE IMPORTED)
endif()
find_package(PCL REQUIRED COMPONENTS common io)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)

add_subdirectory(radar_io)
add_subdirectory(sim)
add_subdirectory(doppler)
add_subdirectory(cone_projection)
add_subdirectory(octo_server)
add_subdirectory(bench)

include(CTest)
if(RADAR_FUZZ)
  add_subdirectory(tests/fuzz)  # the fuzz build holds only the harnesses (no GoogleTest tests)
elseif(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
