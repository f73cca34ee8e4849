add_library(phasespace_plot STATIC
  figure.cpp
  theme.cpp
  ticks.cpp
)
target_link_libraries(phasespace_plot PUBLIC phasespace_render)
