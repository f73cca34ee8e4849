add_library(phasespace_scene STATIC
  cost.cpp
  caption.cpp
  overrides.cpp
  parse.cpp
  parse_animation.cpp
  parse_figure.cpp
  parse_initial.cpp
  parse_model.cpp
  parse_panel.cpp
  parse_sim.cpp
  reader.cpp
  scene.cpp
  validate.cpp
  write.cpp
)
phasespace_include_root(phasespace_scene scene)
target_link_libraries(phasespace_scene PUBLIC phasespace_sim phasespace_toml)
