# The project's golden-image tests: every lecture figure and one frame of every lecture animation
# against tests/golden/*.png. CI=1: a missing baseline fails instead of being written.
add_test(NAME GoldenImages
         COMMAND phasespace golden run ${CMAKE_CURRENT_SOURCE_DIR}/manifest.toml
                 --report ${CMAKE_CURRENT_BINARY_DIR}/report)
set_tests_properties(GoldenImages PROPERTIES ENVIRONMENT "CI=1" TIMEOUT 600)

# the golden-image workflow: manifests, fingerprints, reports, and `phasespace golden run`
find_package(nlohmann_json 3.10 REQUIRED)
phasespace_add_test(phasespace_golden_tests
  SOURCES manifest_test.cpp golden_cli_test.cpp baseline_sets_test.cpp ci_test.cpp frames_test.cpp
  LIBRARIES phasespace_golden nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(phasespace_golden_tests PRIVATE
                           PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_golden_tests phasespace)

# `golden review` in headless chromium (skipped, saying so, without chromium): the review tool's
# views, zoom sync, keys and the approve button. puppeteer-core as for ServeInTheBrowser.
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  if(DEFINED ENV{PUPPETEER_DIR})
    set(puppeteer_dir $ENV{PUPPETEER_DIR})
  else()
    set(puppeteer_dir ${PROJECT_SOURCE_DIR}/build/puppeteer)
  endif()
  add_test(NAME GoldenReviewInTheBrowser
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/review_browser_test.mjs
                   $<TARGET_FILE:phasespace> ${CMAKE_CURRENT_BINARY_DIR}/review-browser-test)
  set_tests_properties(GoldenReviewInTheBrowser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "PUPPETEER_DIR=${puppeteer_dir}")
  # the frame strip of a frames case: a click on a frame shows its kept images in the views
  add_test(NAME GoldenFrameStripInTheBrowser
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/frames_browser_test.mjs
                   $<TARGET_FILE:phasespace> ${CMAKE_CURRENT_BINARY_DIR}/frames-browser-test)
  set_tests_properties(GoldenFrameStripInTheBrowser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "PUPPETEER_DIR=${puppeteer_dir}")
endif()
if(PHASESPACE_SANITIZE)
  # GCC 12 at -O1 under the sanitizers warns falsely on std::regex's std::function moves
  # (-Wmaybe-uninitialized); the release build keeps the warning for this file too
  set_source_files_properties(golden_cli_test.cpp PROPERTIES
                              COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
