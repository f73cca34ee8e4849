add_library(phasespace_sim STATIC
  ensemble.cpp
  initial_conditions.cpp
  registry.cpp
  recording.cpp
  run.cpp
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
