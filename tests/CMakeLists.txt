include(GoogleTest)

# One GoogleTest executable per layer, mirroring src/; every test case is its own ctest test.
# ENVIRONMENT: optional VAR=value for every test case of the executable.
function(phasespace_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;ENVIRONMENT" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE PHASESPACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             PHASESPACE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300
                       ENVIRONMENT "${ARG_ENVIRONMENT}")
endfunction()

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(text)
add_subdirectory(analysis)
add_subdirectory(scene)
add_subdirectory(io)
add_subdirectory(compare)
add_subdirectory(plot)
add_subdirectory(figure)
add_subdirectory(animation)
add_subdirectory(app)
add_subdirectory(server)
add_subdirectory(render)
add_subdirectory(fuzz)
add_subdirectory(leak)
add_subdirectory(golden)
add_subdirectory(layers)

# The GL backend libraries are opened with dlopen on first render, never linked (start-up of
# commands that do not render); a library that cannot be loaded is a one-line error. Not in the
# sanitizer build, which links them (src/render/CMakeLists.txt).
if(NOT PHASESPACE_SANITIZE)
add_test(NAME phasespace_links_no_gl_backend
         COMMAND sh -c "! readelf -d \"$1\" | grep -E 'NEEDED.*\\[lib(OSMesa|EGL|LLVM)'"
                 sh $<TARGET_FILE:phasespace>)
# fake_gl(<name> <libraries> <args>): runs `phasespace <args>` (stderr into the output, $d the
# fake folder) with empty files standing for <libraries> first on LD_LIBRARY_PATH (dlopen: "file
# too short"), then prints "exit N".
function(fake_gl name libraries args)
  set(files "")
  foreach(lib ${libraries})
    string(APPEND files ": >\"$d/${lib}\" && ")
  endforeach()
  add_test(NAME ${name}
           COMMAND sh -c "d=$(mktemp -d) && ${files}LD_LIBRARY_PATH=\"$d\" \"$1\" 2>&1 ${args}; s=$?; rm -rf \"$d\"; echo \"exit $s\""
                   sh $<TARGET_FILE:phasespace>)
endfunction()
set(fake_osmesa "libOSMesa.so.8;libOSMesa.so")
set(fake_egl "libEGL.so.1;libEGL.so")
# an explicit backend that cannot be loaded: one line, the environment's exit code
fake_gl(phasespace_backend_library_unloadable "${fake_osmesa}" "info --backend osmesa")
set_tests_properties(phasespace_backend_library_unloadable PROPERTIES
  PASS_REGULAR_EXPRESSION "^phasespace: error: osmesa: cannot load libOSMesa\\.so\\.8 or libOSMesa\\.so \\([^\n]*file too short[^\n]*\\); install it or choose another --backend\nexit 5\n$")
fake_gl(phasespace_backend_egl_library_unloadable "${fake_egl}" "info --backend egl")
set_tests_properties(phasespace_backend_egl_library_unloadable PROPERTIES
  PASS_REGULAR_EXPRESSION "^phasespace: error: egl: cannot load libEGL\\.so\\.1 or libEGL\\.so \\([^\n]*file too short[^\n]*\\); install it or choose another --backend\nexit 5\n$")
# auto passes over a backend whose library does not load, says so, and renders with the next
fake_gl(phasespace_backend_auto_falls_back_to_egl "${fake_osmesa}" "info --backend auto")
set_tests_properties(phasespace_backend_auto_falls_back_to_egl PROPERTIES
  PASS_REGULAR_EXPRESSION "^phasespace +[0-9.]+\nbackend +egl \\(chosen by auto; osmesa: cannot load libOSMesa\\.so\\.8 [^\n]*file too short[^\n]*\\)\nGL_VERSION +4\\.5[^\n]*\n.*exit 0\n$")
fake_gl(phasespace_backend_auto_renders_without_osmesa "${fake_osmesa}"
        "render ${PROJECT_SOURCE_DIR}/tests/data/scenes/full.toml -o $d/full.png >/dev/null")
set_tests_properties(phasespace_backend_auto_renders_without_osmesa PROPERTIES
  PASS_REGULAR_EXPRESSION "^phasespace: rendered [^\n]*full\\.toml in [0-9]+ ms\nexit 0\n$")
fake_gl(phasespace_backend_auto_without_egl_uses_osmesa "${fake_egl}" "info --backend auto")
set_tests_properties(phasespace_backend_auto_without_egl_uses_osmesa PROPERTIES
  PASS_REGULAR_EXPRESSION "^phasespace +[0-9.]+\nbackend +osmesa\nGL_VERSION +4\\.5[^\n]*\n.*exit 0\n$")
# no backend loads: one line naming both reasons
fake_gl(phasespace_backend_auto_none_loads "${fake_osmesa};${fake_egl}" "info --backend auto")
set_tests_properties(phasespace_backend_auto_none_loads PROPERTIES
  PASS_REGULAR_EXPRESSION "^phasespace: error: osmesa: cannot load libOSMesa\\.so\\.8 [^\n]*; egl: cannot load libEGL\\.so\\.1 [^\n]*\nexit 5\n$")
endif()

# The installed package used by an out-of-tree project (tests/consumer): cmake --install into a
# prefix under the build folder, configure, build and test the consumer against it. Not under
# the sanitizers: the consumer would need their flags to link the instrumented libraries.
if(NOT PHASESPACE_SANITIZE)
  add_test(NAME ConsumerOfTheInstalledPackage
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DWORK=${PROJECT_BINARY_DIR}/consumer -P
                   ${PROJECT_SOURCE_DIR}/tests/consumer/run_consumer.cmake)
  set_tests_properties(ConsumerOfTheInstalledPackage PROPERTIES TIMEOUT 300)
  find_program(PHASESPACE_CCACHE ccache)
  if(PHASESPACE_CCACHE)  # the consumer's compile is cached across runs
    set_tests_properties(ConsumerOfTheInstalledPackage PROPERTIES
                         ENVIRONMENT "CMAKE_CXX_COMPILER_LAUNCHER=${PHASESPACE_CCACHE}")
  endif()
endif()
