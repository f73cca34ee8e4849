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
add_test(NAME phasespace_backend_library_unloadable
         COMMAND sh -c "d=$(mktemp -d) && : >\"$d/libOSMesa.so.8\" && : >\"$d/libOSMesa.so\" && LD_LIBRARY_PATH=\"$d\" \"$1\" info --backend osmesa; s=$?; rm -rf \"$d\"; exit $s"
                 sh $<TARGET_FILE:phasespace>)
set_tests_properties(phasespace_backend_library_unloadable PROPERTIES
  PASS_REGULAR_EXPRESSION "^phasespace: error: osmesa: cannot load libOSMesa\\.so\\.8 or libOSMesa\\.so \\([^\n]*file too short[^\n]*\\); install it or choose another --backend\n$")
endif()
