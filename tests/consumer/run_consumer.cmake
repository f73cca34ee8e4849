# cmake -DBUILD=<phasespace build> -DSOURCE=<phasespace source> -DWORK=<scratch> -P run_consumer.cmake
# Installs the phasespace build into WORK/prefix, configures tests/consumer against it, builds it
# and runs its ctest tests (the matcher's and phasespace_add_golden_test's).
file(REMOVE_RECURSE ${WORK})
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "failed (${code}): ${ARGN}")
  endif()
endfunction()
step(${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix)
foreach(f bin/phasespace lib/cmake/Phasespace/PhasespaceConfig.cmake
        include/phasespace/golden/gtest_matcher.h include/phasespace/compare/compare.h
        share/doc/phasespace/golden.md)
  if(NOT EXISTS ${WORK}/prefix/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
set(launcher)
if(DEFINED ENV{CMAKE_CXX_COMPILER_LAUNCHER})
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=$ENV{CMAKE_CXX_COMPILER_LAUNCHER})
endif()
step(${CMAKE_COMMAND} -S ${SOURCE}/tests/consumer -B ${WORK}/build -G Ninja
     -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${WORK}/prefix ${launcher})
step(${CMAKE_COMMAND} --build ${WORK}/build)
step(${CMAKE_CTEST_COMMAND} --test-dir ${WORK}/build --output-on-failure)
message(STATUS "the consumer built against ${WORK}/prefix and its tests passed")
