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

# The request checks of `phasespace serve` (server/requests.h), a target of their own.
find_package(nlohmann_json 3.10 REQUIRED)
add_library(phasespace_request_checks STATIC request_checks.cpp)
target_include_directories(phasespace_request_checks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phasespace_request_checks PUBLIC phasespace_server_requests
                      PRIVATE nlohmann_json::nlohmann_json)

if(PHASESPACE_FUZZ)
  add_executable(phasespace_request_fuzz request_fuzz.cpp)
  target_link_libraries(phasespace_request_fuzz PRIVATE phasespace_request_checks)
  target_link_options(phasespace_request_fuzz PRIVATE -fsanitize=fuzzer)
  set_target_properties(phasespace_request_fuzz PROPERTIES
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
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
phasespace_add_test(phasespace_request_fuzz_regression_tests
  SOURCES request_regression_test.cpp
  LIBRARIES phasespace_request_checks)
