# The fuzz targets' properties (fuzz_checks), built in every configuration: the fuzz preset links
# them into libFuzzer executables, the other builds into the regression test that replays
# tests/data/fuzz-regressions.
phasespace_embed(phasespace_fuzz_base fuzz_base FILES
  ${PROJECT_SOURCE_DIR}/tests/data/scenes/full.toml
)
add_library(phasespace_fuzz_checks STATIC fuzz_checks.cpp)
target_include_directories(phasespace_fuzz_checks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phasespace_fuzz_checks PUBLIC phasespace_scene phasespace_io phasespace_golden
                      phasespace_session
                      PRIVATE phasespace_fuzz_base)

if(PHASESPACE_FUZZ)
  foreach(target scene set png manifest command expression)
    add_executable(phasespace_${target}_fuzz ${target}_fuzz.cpp)
    target_link_libraries(phasespace_${target}_fuzz PRIVATE phasespace_fuzz_checks)
    target_link_options(phasespace_${target}_fuzz PRIVATE -fsanitize=fuzzer)
    set_target_properties(phasespace_${target}_fuzz PROPERTIES
                          RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  endforeach()
  return()
endif()

phasespace_add_test(phasespace_fuzz_regression_tests
  SOURCES fuzz_regression_test.cpp
  LIBRARIES phasespace_fuzz_checks)
