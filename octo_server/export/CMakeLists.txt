# octo_export: the files of a prefix (.bt, .ot, .pcd, slice, views), written atomically as one set,
# and reading a saved map back (--resume).
add_library(octo_export
  src/atomic_file.cpp
  src/atomic_file_set.cpp
  src/export_set.cpp
  src/exports.cpp
  src/hit_views_file.cpp
  src/map_resume.cpp
)
target_include_directories(octo_export PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(ZLIB REQUIRED)  # CRC-32 of each saved file
target_include_directories(octo_export PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(octo_export PUBLIC octo_map
  PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})
radar_set_target_options(octo_export)
radar_asan_clone(octo_export)
