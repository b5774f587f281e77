# Sanitizer copies of the project's libraries, for the soak test (label "soak"):
# radar_asan_clone(TARGET) creates TARGET_asan, a static library compiled from TARGET's own
# sources with TARGET's include directories, definitions, options and language settings, plus
# ${RADAR_SOAK_SANITIZE_FLAGS}: AddressSanitizer and UndefinedBehaviorSanitizer in one build (one
# copy of the libraries, not two; UB is fatal, so it fails the soak). It links what TARGET links, with the same PUBLIC / PRIVATE split; libraries
# that have an _asan clone are replaced by that clone, so clone dependencies first. Call it at
# the end of the CMakeLists.txt that defines TARGET (its imported dependencies are visible only
# there). Nothing here changes the original targets; the clones are built only when a test links
# them.

set(RADAR_SOAK_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined)

# The clone of a link item: NAME_asan when that target exists (also inside $<LINK_ONLY:...>).
function(radar_asan_link_item item out)
  if(item MATCHES "^\\$<LINK_ONLY:(.+)>$")
    set(inner ${CMAKE_MATCH_1})
    if(TARGET ${inner}_asan)
      set(item "$<LINK_ONLY:${inner}_asan>")
    endif()
  elseif(TARGET ${item}_asan)
    set(item ${item}_asan)
  endif()
  set(${out} "${item}" PARENT_SCOPE)
endfunction()

function(radar_asan_clone target)
  set(clone ${target}_asan)
  get_target_property(dir ${target} SOURCE_DIR)
  get_target_property(srcs ${target} SOURCES)
  set(abs_srcs)
  foreach(src IN LISTS srcs)
    if(IS_ABSOLUTE "${src}" OR src MATCHES "^\\$<")
      list(APPEND abs_srcs "${src}")
    else()
      list(APPEND abs_srcs "${dir}/${src}")
    endif()
  endforeach()
  add_library(${clone} STATIC EXCLUDE_FROM_ALL ${abs_srcs})
  foreach(prop INCLUDE_DIRECTORIES COMPILE_DEFINITIONS COMPILE_OPTIONS COMPILE_FEATURES
               INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES
               INTERFACE_COMPILE_DEFINITIONS INTERFACE_COMPILE_FEATURES
               CXX_STANDARD CXX_STANDARD_REQUIRED CXX_EXTENSIONS LINK_OPTIONS INTERFACE_LINK_OPTIONS)
    get_target_property(value ${target} ${prop})
    if(NOT "${value}" MATCHES "-NOTFOUND$")
      set_property(TARGET ${clone} PROPERTY ${prop} "${value}")
    endif()
  endforeach()
  # The original's SYSTEM include folders stay SYSTEM (no warnings from third-party headers).
  get_target_property(system_dirs ${target} INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  if(system_dirs)
    target_include_directories(${clone} SYSTEM PRIVATE ${system_dirs})
  endif()
  foreach(prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
    get_target_property(libs ${target} ${prop})
    if(NOT "${libs}" MATCHES "-NOTFOUND$")
      set(mapped)
      foreach(lib IN LISTS libs)
        radar_asan_link_item("${lib}" lib)
        list(APPEND mapped "${lib}")
      endforeach()
      set_property(TARGET ${clone} PROPERTY ${prop} "${mapped}")
    endif()
  endforeach()
  target_compile_options(${clone} PRIVATE ${RADAR_SOAK_SANITIZE_FLAGS} -fno-omit-frame-pointer)
  target_link_options(${clone} PUBLIC ${RADAR_SOAK_SANITIZE_FLAGS})
endfunction()
