# `phasespace serve`: the request handling over loopback (httplib's client), and the page in a
# real browser (Debian's chromium, headless, driven by puppeteer-core from npm).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib>=0.11)
find_package(nlohmann_json 3.10 REQUIRED)
phasespace_add_test(phasespace_server_tests
  SOURCES server_test.cpp review_test.cpp
  LIBRARIES phasespace_server PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
# The second round (scrubber, play stream, downloads, force controls): downloads are compared
# with the CLI's own output, so the test runs the phasespace binary; its temporary files go to
# a folder of its own (TMPDIR), which must stay empty.
set(live_tmp ${CMAKE_CURRENT_BINARY_DIR}/live-tmp)
file(MAKE_DIRECTORY ${live_tmp})
phasespace_add_test(phasespace_serve_live_tests
  SOURCES serve_live_test.cpp
  LIBRARIES phasespace_server PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  ENVIRONMENT "TMPDIR=${live_tmp}")
target_compile_definitions(phasespace_serve_live_tests PRIVATE
                           PHASESPACE_CLI="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_serve_live_tests phasespace)
# GCC 12 at -O2 with the sanitizers reports a false -Wmaybe-uninitialized inside libstdc++'s
# <regex> (std::function in regex_automaton.h), which httplib.h includes: not this code.
if(PHASESPACE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(phasespace_server_tests PRIVATE -Wno-maybe-uninitialized)
  target_compile_options(phasespace_serve_live_tests PRIVATE -Wno-maybe-uninitialized)
endif()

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
  # 20 clients changing sliders for 30 s on loopback: no failed request, a clean exit, RSS at
  # the end within 20 % of after warm-up (not under the sanitizers, whose quarantine grows)
  if(NOT PHASESPACE_SANITIZE)
    add_test(NAME ServeUnderLoad
             COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/serve_load.mjs
                     $<TARGET_FILE:phasespace> 20 30
                     ${PROJECT_SOURCE_DIR}/assets/scenes/five-schemes.toml)
    set_tests_properties(ServeUnderLoad PROPERTIES TIMEOUT 180)
  endif()
else()
  message(STATUS "node not found: the ServeInTheBrowser and ServeUnderLoad tests are not added")
endif()

# The command line: SIGINT ends the server with exit code 0 (the URL is waited for, not slept
# for); bad flags, scenes and addresses are one line and the table's exit code.
add_test(NAME ServeStopsOnSigintWithExitZero
         COMMAND sh -c "rm -f \"$2\"; \"$1\" serve --port 0 >\"$2\" 2>/dev/null & p=$!; i=0; while ! grep -q token \"$2\" 2>/dev/null && [ $i -lt 1200 ]; do sleep 0.05; i=$((i+1)); done; kill -INT $p; wait $p; echo \"exit $?\"; sed 's/=.*/=/' \"$2\""
                 sh $<TARGET_FILE:phasespace> ${CMAKE_CURRENT_BINARY_DIR}/sigint-url.txt)
set_tests_properties(ServeStopsOnSigintWithExitZero PROPERTIES TIMEOUT 120
  PASS_REGULAR_EXPRESSION "^exit 0\nhttp://127\\.0\\.0\\.1:[0-9]+/\\?token=\n$")
function(serve_fails name regex)
  add_test(NAME ${name} COMMAND sh -c "\"$0\" serve \"$@\" 2>&1; echo \"exit $?\"" $<TARGET_FILE:phasespace> ${ARGN})
  set_tests_properties(${name} PROPERTIES TIMEOUT 60 PASS_REGULAR_EXPRESSION "${regex}")
endfunction()
serve_fails(ServeRefusesAMissingScene "^phasespace: error: [^\n]*no-such-scene\\.toml[^\n]*\nexit 3\n$"
            ${CMAKE_CURRENT_BINARY_DIR}/no-such-scene.toml --port 0)
serve_fails(ServeRefusesABadScene "^phasespace: error: --set model\\.k=-1: model\\.k: [^\n]*\nexit 2\n$"
            ${PROJECT_SOURCE_DIR}/tests/data/scenes/serve-euler.toml --set model.k=-1 --port 0)
serve_fails(ServeRefusesABadPort "^phasespace: error: --port: expected 0 \\.\\.\\. 65535\nexit 2\n$" --port 70000)
serve_fails(ServeCannotBindAForeignAddress
            "^phasespace: warning: serving on 192\\.0\\.2\\.1[^\n]*\nphasespace: error: serve: cannot listen on 192\\.0\\.2\\.1:0 [^\n]*\nexit 5\n$"
            --host 192.0.2.1 --port 0)

# --open: the URL goes to $BROWSER when set, else to xdg-open on PATH (here fakes that write
# their argument to a file; the test waits for the file, then stops the server).
foreach(via browser xdg)
  set(fake ${CMAKE_CURRENT_BINARY_DIR}/fake-${via})
  file(MAKE_DIRECTORY ${fake})
  if(via STREQUAL "browser")
    set(env "BROWSER=${fake}/open-url")
    set(name open-url)
  else()
    set(env "BROWSER=")
    set(name xdg-open)
  endif()
  file(WRITE ${fake}/${name} "#!/bin/sh\nprintf '%s\\n' \"$1\" > \"$(dirname \"$0\")/opened.tmp\"\nmv \"$(dirname \"$0\")/opened.tmp\" \"$(dirname \"$0\")/opened.txt\"\n")
  file(CHMOD ${fake}/${name} PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  add_test(NAME ServeOpenGivesTheUrlTo_${via}
           COMMAND sh -c "rm -f \"$2/opened.txt\" \"$2/url.txt\"; PATH=\"$2:$PATH\" \"$1\" serve --port 0 --open >\"$2/url.txt\" 2>/dev/null & p=$!; i=0; while [ ! -f \"$2/opened.txt\" ] && [ $i -lt 1200 ]; do sleep 0.05; i=$((i+1)); done; kill -INT $p; wait $p; echo \"exit $?\"; if cmp -s \"$2/url.txt\" \"$2/opened.txt\"; then echo same; fi; sed 's/=.*/=/' \"$2/opened.txt\""
                   sh $<TARGET_FILE:phasespace> ${fake})
  set_tests_properties(ServeOpenGivesTheUrlTo_${via} PROPERTIES TIMEOUT 120 ENVIRONMENT "${env}"
    PASS_REGULAR_EXPRESSION "^exit 0\nsame\nhttp://127\\.0\\.0\\.1:[0-9]+/\\?token=\n$")
endforeach()
