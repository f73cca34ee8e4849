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

add_subdirectory(sim)
add_subdirectory(text)
add_subdirectory(analysis)
add_subdirectory(scene)
add_subdirectory(io)
add_subdirectory(compare)
add_subdirectory(plot)
add_subdirectory(app)
add_subdirectory(render)
add_subdirectory(fuzz)
add_subdirectory(leak)
add_subdirectory(golden)
