# The leak check runs the sanitized phasespace binary: asan builds (PHASESPACE_SANITIZE) only.
if(NOT PHASESPACE_SANITIZE)
  return()
endif()
add_executable(phasespace_deliberate_leak deliberate_leak.cpp)
target_link_libraries(phasespace_deliberate_leak PRIVATE phasespace_options)
phasespace_add_test(phasespace_leak_tests
  SOURCES leak_test.cpp
  LIBRARIES phasespace_core)
target_compile_definitions(phasespace_leak_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>"
                           PHASESPACE_LEAK_EXE="$<TARGET_FILE:phasespace_deliberate_leak>")
add_dependencies(phasespace_leak_tests phasespace phasespace_deliberate_leak)
