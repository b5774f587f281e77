# libFuzzer harnesses of every parser that reads bytes from outside (issue 18), built only in the
# fuzz build (-DRADAR_FUZZ=ON with clang, cmake/RadarFuzz.cmake; scripts/fuzz). Each harness
# tests/fuzz/NAME/fuzz_NAME.cpp calls the function the product calls; NAME/corpus/ holds its seeds
# (valid inputs, written by fuzz_make_seeds or copied from config/) and the regression inputs of
# what it found, NAME/NAME.dict its dictionary when it has one.
#
# CTest runs each harness over its whole corpus and then for RUNS more executions, at most
# RADAR_FUZZ_MAX_S seconds (label "fuzz"), through run_harness.sh, which fails on a crash, a
# leak, undefined behaviour or an input slower than 30 s.
add_custom_target(fuzz_harnesses)
set(RADAR_FUZZ_RUNS_SCALE 1 CACHE STRING "Multiplier of every harness's CTest execution count")
set(RADAR_FUZZ_MAX_S 90 CACHE STRING "Upper bound of each harness's CTest run in seconds")
# CTest runs are reproducible: one seed, the same inputs every time (a CI verdict does not hang on
# the draw); campaigns (scripts/fuzz) draw a new seed each run.
set(RADAR_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of the CTest runs")

# radar_add_fuzzer(NAME RUNS N LIBS libs...): fuzz_NAME from NAME/fuzz_NAME.cpp, run N times in CTest.
function(radar_add_fuzzer name)
  cmake_parse_arguments(F "" "RUNS" "LIBS" ${ARGN})
  add_executable(fuzz_${name} ${name}/fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  radar_set_target_options(fuzz_${name})
  add_dependencies(fuzz_harnesses fuzz_${name})
  math(EXPR runs "${F_RUNS} * ${RADAR_FUZZ_RUNS_SCALE}")
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_harness.sh $<TARGET_FILE:fuzz_${name}>
                   ${CMAKE_CURRENT_SOURCE_DIR}/${name} ${CMAKE_CURRENT_BINARY_DIR}/work/${name} -runs=${runs}
                   -max_total_time=${RADAR_FUZZ_MAX_S} -seed=${RADAR_FUZZ_SEED})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 900)
endfunction()

# RUNS: 8 times what takes about 20 s at the rates measured while the 2-core machine was loaded by
# five builds (executions per second: bag_message 4900, echo 3400, views 460, pose 370, usb 300,
# ot 240, wire 220, http 120, config 50, vco 45, bag 22, scene 6); at 1/8 of these RUNS the whole
# set took 16 s on the 2 cores once they were free, so these take a few minutes.
radar_add_fuzzer(wire RUNS 32000 LIBS radar_link)
radar_add_fuzzer(echo RUNS 320000 LIBS radar_link radar_signal)
radar_add_fuzzer(bag_message RUNS 640000 LIBS radar_bag radar_signal)
radar_add_fuzzer(bag RUNS 3200 LIBS radar_bag)
radar_add_fuzzer(pose RUNS 48000 LIBS radar_pose)
radar_add_fuzzer(config RUNS 6400 LIBS octo_config)
radar_add_fuzzer(scene RUNS 800 LIBS radar_sim)
radar_add_fuzzer(views RUNS 64000 LIBS octo_export)
radar_add_fuzzer(ot RUNS 32000 LIBS octo_export)
radar_add_fuzzer(vco RUNS 6400 LIBS radar_usb)
radar_add_fuzzer(usb RUNS 40000 LIBS radar_usb)
radar_add_fuzzer(http RUNS 16000 LIBS octo_live_parse)

# The seed writer (not a fuzzer): scripts/fuzz --seeds runs it into this folder.
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE octo_export radar_bag radar_link radar_pose radar_usb)
radar_set_target_options(fuzz_make_seeds)
