# Fuzzing (docs/testing.md, "Fuzzing"). The entry functions (fuzz_<library>.cc) are built in
# every build: test_fuzz_replay runs the seed and regression inputs through them. The libFuzzer
# programs fuzz_<target> only with ADAPTUNE_BUILD_FUZZERS (clang; scripts/fuzz.sh); each links
# only the libraries its reader needs.
add_library(adaptune_fuzz_data STATIC fuzz_data.cc)
target_link_libraries(adaptune_fuzz_data PUBLIC adaptune_data)
add_library(adaptune_fuzz_identify STATIC fuzz_identify.cc)
target_link_libraries(adaptune_fuzz_identify PUBLIC adaptune_identify)
add_library(adaptune_fuzz_design STATIC fuzz_design.cc)
target_link_libraries(adaptune_fuzz_design PUBLIC adaptune_design)
foreach(lib data identify design)
  target_compile_definitions(adaptune_fuzz_${lib} PRIVATE ADAPTUNE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()

add_executable(test_fuzz_replay replay_test.cc fuzz_targets.cc)
target_link_libraries(test_fuzz_replay PRIVATE adaptune_fuzz_data adaptune_fuzz_identify
                      adaptune_fuzz_design GTest::gtest GTest::gtest_main)
target_compile_definitions(test_fuzz_replay PRIVATE ADAPTUNE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_fuzz_replay DISCOVERY_TIMEOUT 60)

if(ADAPTUNE_BUILD_FUZZERS)
  # target, entry function, library
  set(_fuzz_targets sim_config FuzzSimConfig data  identify_spec FuzzIdentifySpec identify
                    design_problem FuzzDesignProblem design  csv FuzzCsv data  mat5 FuzzMat5 data)
  set(_fuzzers "")
  while(_fuzz_targets)
    list(POP_FRONT _fuzz_targets target entry lib)
    add_executable(fuzz_${target} fuzz_main.cc)
    target_link_libraries(fuzz_${target} PRIVATE adaptune_fuzz_${lib})
    target_compile_definitions(fuzz_${target} PRIVATE ADAPTUNE_FUZZ_ENTRY=${entry})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    list(APPEND _fuzzers fuzz_${target})
  endwhile()
  add_custom_target(fuzzers DEPENDS ${_fuzzers})
endif()
