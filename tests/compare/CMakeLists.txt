# tests of src/compare and of the `phasespace compare` command
find_package(nlohmann_json 3.10 REQUIRED)
phasespace_add_test(phasespace_compare_tests
  SOURCES pixel_diff_test.cpp metrics_test.cpp compare_test.cpp compare_cli_test.cpp ssim_test.cpp
          delta_e_test.cpp compare_gif_test.cpp
  LIBRARIES phasespace_compare nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(phasespace_compare_tests PRIVATE
                           PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_compare_tests phasespace)

# The counts and overlay image against the real pixelmatch 7 (node + PIXELMATCH_DIR, else skipped).
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  add_test(NAME CompareAgainstPixelmatch
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/pixelmatch_check.mjs
                   $<TARGET_FILE:phasespace> ${CMAKE_CURRENT_BINARY_DIR}/pixelmatch-check)
  set_tests_properties(CompareAgainstPixelmatch PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
else()
  message(STATUS "node not found: the CompareAgainstPixelmatch test is not added")
endif()
