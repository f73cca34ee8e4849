# Scene -> plot: the scene's runs, its panels as plot panels, and its image through one canvas.
add_library(phasespace_figure STATIC
  render.cpp
  scene_figure.cpp
)
phasespace_include_root(phasespace_figure figure)
target_link_libraries(phasespace_figure PUBLIC phasespace_scene phasespace_analysis
                      phasespace_plot phasespace_render phasespace_io)
