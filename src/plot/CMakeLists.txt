add_library(phasespace_plot STATIC
  colormap.cpp
  density.cpp
  figure.cpp
  theme.cpp
  ticks.cpp
)
phasespace_include_root(phasespace_plot plot)
# the binning loop vectorises only without trapping math (no value changes: see density.cpp)
set_source_files_properties(density.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
target_link_libraries(phasespace_plot PUBLIC phasespace_render phasespace_text)
