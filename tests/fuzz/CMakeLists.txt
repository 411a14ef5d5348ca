# SPDX-License-Identifier: GPL-3.0-or-later
# Fuzz harnesses (issue 21) of the frame, nozzle command, jet-field, option and settings parsers
# and of the tracker fed whole frame sequences. With -DSORTER_FUZZ=ON (clang; scripts/fuzz) they
# are libFuzzer programs under AddressSanitizer and UndefinedBehaviorSanitizer; in every other
# build each replays its seed corpus (corpus/<target>/) as a test, and fuzz.short runs
# scripts/fuzz for a few seconds per target where clang and libFuzzer are installed.
set(fuzz_targets frame nozzle_commands jet_field options tracker)
set(fuzz_libs_frame sorter::exchange)
set(fuzz_libs_nozzle_commands sorter::exchange)
set(fuzz_libs_jet_field sorter::exchange)
set(fuzz_libs_options sorter::tracking)
set(fuzz_libs_tracker sorter::tracking)

if(SORTER_FUZZ)
  # Tracing every comparison of the tracker's arithmetic (Eigen, the assignment solver) took two
  # thirds of the fuzz_tracker's time (perf) for little guidance: its branches are counted still.
  target_compile_options(sorter_tracking PRIVATE -fno-sanitize-coverage=trace-cmp)
endif()

foreach(target IN LISTS fuzz_targets)
  set(sources fuzz_${target}.cpp)
  if(target STREQUAL "jet_field")  # the plugin's reader, which needs no LIGGGHTS
    list(APPEND sources ${PROJECT_SOURCE_DIR}/liggghts-plugin/src/jet_field.cpp)
  endif()
  if(SORTER_FUZZ)
    set(program fuzz_${target})
    add_executable(${program} ${sources})
    target_link_options(${program} PRIVATE -fsanitize=fuzzer)
  else()
    set(program fuzz_${target}_replay)
    add_executable(${program} ${sources} replay_main.cpp)
    target_link_libraries(${program} PRIVATE Boost::filesystem)
    add_test(NAME fuzz.${target}.corpus COMMAND ${program} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    set_tests_properties(fuzz.${target}.corpus PROPERTIES LABELS unit)
  endif()
  target_include_directories(${program} PRIVATE ${PROJECT_SOURCE_DIR}/liggghts-plugin/src)
  target_link_libraries(${program} PRIVATE ${fuzz_libs_${target}})
  sorter_target_warnings(${program})
endforeach()

if(NOT SORTER_FUZZ)
  find_program(fuzz_clang clang++)
  if(fuzz_clang)
    add_test(NAME fuzz.short COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz --seconds 5
                                     --build-dir ${CMAKE_BINARY_DIR}/fuzz-build)
    set_tests_properties(fuzz.short PROPERTIES LABELS fuzz TIMEOUT 900)
  else()
    message(STATUS "tests/fuzz: no clang++: fuzz.short (scripts/fuzz) not registered")
  endif()
endif()
