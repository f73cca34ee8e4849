add_library(phasespace_plot STATIC
  colormap.cpp
  figure.cpp
  theme.cpp
  ticks.cpp
)
phasespace_include_root(phasespace_plot plot)
target_link_libraries(phasespace_plot PUBLIC phasespace_render phasespace_text)
