add_library(phasespace_sim STATIC
  column_program.cpp
  elementary.cpp
  ensemble.cpp
  expression.cpp
  force.cpp
  force_step.cpp
  initial_conditions.cpp
  registry.cpp
  recording.cpp
  run.cpp
  stepper.cpp
  trajectory.cpp
  schemes/backward_euler.cpp
  schemes/butcher.cpp
  schemes/forward_euler.cpp
  schemes/heun.cpp
  schemes/implicit_midpoint.cpp
  schemes/midpoint.cpp
  schemes/ralston.cpp
  schemes/rk3.cpp
  schemes/rk4.cpp
  schemes/symplectic_euler.cpp
  schemes/symplectic_euler_q.cpp
  schemes/velocity_verlet.cpp
  schemes/yoshida4.cpp
)
phasespace_include_root(phasespace_sim sim)
target_link_libraries(phasespace_sim PUBLIC phasespace_core)
# libquadmath (GCC's, with g++) for the __float128 step matrices (scheme.h: Real)
target_link_libraries(phasespace_sim PUBLIC quadmath)
# Its header lives in GCC's own include folder, which other compilers (clang, the fuzz preset)
# do not search; that folder also holds GCC's intrinsics headers, so only quadmath.h is linked
# into a folder of its own.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  execute_process(COMMAND gcc -print-file-name=include/quadmath.h
                  OUTPUT_VARIABLE quadmath_h OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT EXISTS "${quadmath_h}")
    message(FATAL_ERROR "quadmath.h not found (gcc -print-file-name gave '${quadmath_h}'); "
                        "it comes with Debian's gcc")
  endif()
  set(quadmath_dir ${CMAKE_CURRENT_BINARY_DIR}/quadmath_include)
  file(MAKE_DIRECTORY ${quadmath_dir})
  file(CREATE_LINK ${quadmath_h} ${quadmath_dir}/quadmath.h SYMBOLIC)
  target_include_directories(phasespace_sim SYSTEM PUBLIC ${quadmath_dir})
endif()
