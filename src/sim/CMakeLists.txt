add_library(phasespace_sim STATIC
  placeholder.cpp
)
target_link_libraries(phasespace_sim PUBLIC phasespace_core Eigen3::Eigen Threads::Threads)
