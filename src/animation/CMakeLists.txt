# A scene's run as frames: frame plan, frame renderer, sinks (PNG frames, GIF, video), the
# pipeline between rendering and encoding, and animate_scene joining them.
add_library(phasespace_animation STATIC
  animate.cpp
  frame_plan.cpp
  frame_renderer.cpp
  pipeline.cpp
  sinks.cpp
  streamed_frames.cpp
  video.cpp
  yuv.cpp
)
phasespace_include_root(phasespace_animation animation)
target_link_libraries(phasespace_animation PUBLIC phasespace_figure phasespace_io)
