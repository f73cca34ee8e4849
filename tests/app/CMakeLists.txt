phasespace_add_test(phasespace_app_tests
  SOURCES simulate_cli_test.cpp
  LIBRARIES phasespace_core GTest::gmock)
target_compile_definitions(phasespace_app_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_app_tests phasespace)

phasespace_add_test(phasespace_animate_cli_tests
  SOURCES animate_cli_test.cpp
  LIBRARIES phasespace_core GTest::gmock)
target_compile_definitions(phasespace_animate_cli_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_animate_cli_tests phasespace)

find_package(nlohmann_json 3.10 REQUIRED)
phasespace_add_test(phasespace_interactive_tests
  SOURCES interactive_test.cpp
  LIBRARIES phasespace_app GTest::gmock)

phasespace_add_test(phasespace_interactive_cli_tests
  SOURCES interactive_cli_test.cpp
  LIBRARIES phasespace_core nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(phasespace_interactive_cli_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_interactive_cli_tests phasespace)
phasespace_add_test(phasespace_bad_input_tests
  SOURCES bad_input_test.cpp
  LIBRARIES phasespace_core GTest::gmock)
target_compile_definitions(phasespace_bad_input_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_bad_input_tests phasespace)

phasespace_add_test(phasespace_render_watch_tests
  SOURCES render_watch_test.cpp
  LIBRARIES phasespace_core GTest::gmock)
target_compile_definitions(phasespace_render_watch_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_render_watch_tests phasespace)

phasespace_add_test(phasespace_fault_tests
  SOURCES fault_test.cpp
  LIBRARIES phasespace_core GTest::gmock)
target_compile_definitions(phasespace_fault_tests PRIVATE PHASESPACE_EXE="$<TARGET_FILE:phasespace>")
add_dependencies(phasespace_fault_tests phasespace)
