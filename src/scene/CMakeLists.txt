add_library(phasespace_scene STATIC
  parse.cpp
  scene.cpp
  write.cpp
)
phasespace_include_root(phasespace_scene scene)
target_link_libraries(phasespace_scene PUBLIC phasespace_sim phasespace_toml)
