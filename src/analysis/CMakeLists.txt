# The mathematics of the model and its schemes (analysis.h says what it owns); sim and core only.
find_package(glm REQUIRED)
add_library(phasespace_analysis STATIC
  convergence.cpp
  exact.cpp
  force_analysis.cpp
  geometry.cpp
  invariants.cpp
  phase_portrait.cpp
  stability.cpp
  step_matrix.cpp
)
phasespace_include_root(phasespace_analysis analysis)
# Eigen for the step matrix (its type is part of step_matrix.h), and the solves to come.
target_link_libraries(phasespace_analysis PUBLIC phasespace_sim glm::glm Eigen3::Eigen)
