# libFuzzer builds of the parsers (tests/fuzz/, -DRADAR_FUZZ=ON): clang only, in a build folder of
# their own (scripts/fuzz uses build-fuzz, configured with CXX=clang++). Every project target in
# that build is compiled with -fsanitize=fuzzer-no-link,address,undefined (UB is fatal), so the
# harnesses see coverage from the parser libraries they link; only those libraries get built
# (the fuzz_harnesses target). The g++-built Debian libraries (PCL, OctoMap, yaml-cpp) link as
# they are: same libstdc++.
option(RADAR_FUZZ "Build the libFuzzer harnesses of the parsers (clang, a separate build folder)" OFF)
if(RADAR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RADAR_FUZZ=ON needs clang: configure a separate build folder with CXX=clang++ "
                        "(scripts/fuzz does)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# Build type Fuzz (scripts/fuzz): no optimisation flags and assertions kept. Compiling the parser
# libraries a second time is the fuzz build's cost in CI (2 cores); -O1 would double it for a
# faster harness, which the bounded CI runs do not need. (FORCE: project() creates the entry
# empty for a build type it does not know.)
set(CMAKE_CXX_FLAGS_FUZZ "" CACHE STRING "Compiler flags of the Fuzz build type" FORCE)
