# The project's golden-image tests: every lecture figure and one frame of every lecture animation
# against tests/golden/*.png. CI=1: a missing baseline fails instead of being written.
add_test(NAME GoldenImages
         COMMAND phasespace golden run ${CMAKE_CURRENT_SOURCE_DIR}/manifest.toml
                 --report ${CMAKE_CURRENT_BINARY_DIR}/report)
set_tests_properties(GoldenImages PROPERTIES ENVIRONMENT "CI=1" TIMEOUT 600)
