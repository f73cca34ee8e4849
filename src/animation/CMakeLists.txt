# A scene's run as frames: frame plan, frame renderer, sinks (PNG frames, GIF, video).
add_library(phasespace_animation STATIC
  animate.cpp
  video.cpp
)
phasespace_include_root(phasespace_animation animation)
target_link_libraries(phasespace_animation PUBLIC phasespace_figure phasespace_io)
