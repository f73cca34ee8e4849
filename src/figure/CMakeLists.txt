# Scene -> plot (scene_figure.h says what it owns): the scene's runs, its panels as plot panels,
# and its image through one canvas.
add_library(phasespace_figure STATIC
  area.cpp
  convergence_panel.cpp
  density_stream.cpp
  panel.cpp
  phase_panel.cpp
  pieces.cpp
  portrait.cpp
  render.cpp
  runs.cpp
  scene_figure.cpp
  schemes.cpp
  stability_panel.cpp
  sweep_panel.cpp
  time_panel.cpp
)
phasespace_include_root(phasespace_figure figure)
target_link_libraries(phasespace_figure PUBLIC phasespace_scene phasespace_analysis
                      phasespace_plot phasespace_render phasespace_render_vector phasespace_io)
