add_library(phasespace_analysis STATIC convergence.cpp exact.cpp step_matrix.cpp)
    target_link_libraries(phasespace_analysis PUBLIC phasespace_sim)
