# `phasespace serve`: the request handling over loopback (httplib's client), and the page in a
# real browser (Debian's chromium, headless, driven by puppeteer-core from npm).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib>=0.11)
find_package(nlohmann_json 3.10 REQUIRED)
phasespace_add_test(phasespace_server_tests
  SOURCES server_test.cpp
  LIBRARIES phasespace_server PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)

# The page in headless chromium (skipped, saying so, without chromium). puppeteer-core comes
# from npm into build/puppeteer (scripts/test.sh, .ci/run) or $PUPPETEER_DIR.
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  if(DEFINED ENV{PUPPETEER_DIR})
    set(puppeteer_dir $ENV{PUPPETEER_DIR})
  else()
    set(puppeteer_dir ${PROJECT_SOURCE_DIR}/build/puppeteer)
  endif()
  add_test(NAME ServeInTheBrowser
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/serve_browser_test.mjs
                   $<TARGET_FILE:phasespace> ${CMAKE_CURRENT_BINARY_DIR}/browser-test
                   ${PROJECT_SOURCE_DIR}/tests/data/scenes/serve-euler.toml
                   ${PROJECT_SOURCE_DIR}/assets/scenes/five-schemes.toml)
  set_tests_properties(ServeInTheBrowser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "PUPPETEER_DIR=${puppeteer_dir};SERVE_SCREENSHOT=${CMAKE_CURRENT_BINARY_DIR}/serve-page.png")
else()
  message(STATUS "node not found: the ServeInTheBrowser test is not added")
endif()
