# The layer order: checked over the #include lines (scripts/check_layers.py) and by the build
# (each library sees only the headers of the libraries it links).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(check ${PROJECT_SOURCE_DIR}/scripts/check_layers.py)

add_test(NAME LayerOrderOfTheSourceTree COMMAND Python3::Interpreter ${check})

# A planted upward include in a throw-away tree: the check must name it and fail.
set(planted ${CMAKE_CURRENT_BINARY_DIR}/planted)
add_test(NAME LayerOrderCatchesAnUpwardInclude
         COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1/sim\" \"$1/plot\" && : >\"$1/plot/figure.h\" && printf '#include \"core/error.h\"\\n#include \"plot/figure.h\"\\n' >\"$1/sim/run.cpp\" && \"$2\" \"$3\" --root \"$1\"; s=$?; echo \"exit $s\""
                 sh ${planted} $<TARGET_FILE:Python3::Interpreter> ${check})
set_tests_properties(LayerOrderCatchesAnUpwardInclude PROPERTIES PASS_REGULAR_EXPRESSION
  "^[^\n]*planted/sim/run\\.cpp:2: sim includes plot/, a layer above it \\(order: core < sim < [^\n]*\\)\nexit 1\n$")

# The build itself: a file of the sim layer that includes a plot header does not compile.
add_library(layers_planted_upward_include OBJECT EXCLUDE_FROM_ALL planted_upward_include.cpp)
target_link_libraries(layers_planted_upward_include PRIVATE phasespace_sim)
add_library(layers_planted_downward_include OBJECT EXCLUDE_FROM_ALL planted_downward_include.cpp)
target_link_libraries(layers_planted_downward_include PRIVATE phasespace_sim)
add_test(NAME UpwardIncludeDoesNotCompile
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layers_planted_upward_include)
set_tests_properties(UpwardIncludeDoesNotCompile PROPERTIES
  PASS_REGULAR_EXPRESSION "plot/figure\\.h: No such file or directory" RUN_SERIAL ON)
add_test(NAME DownwardIncludeCompiles
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layers_planted_downward_include)
set_tests_properties(DownwardIncludeCompiles PROPERTIES RUN_SERIAL ON)
