# ---------------------------------------------------------------------------------------------
# Text, CPU side (no GL): font loading, glyph atlas, markup layout and measurement.
# ---------------------------------------------------------------------------------------------
add_library(phasespace_text STATIC
  text_placeholder.cpp
)
target_link_libraries(phasespace_text PUBLIC phasespace_io)


# ---------------------------------------------------------------------------------------------
# GL: context backends (OSMesa, EGL), loader, RAII objects, shaders, Canvas, readback.
# ---------------------------------------------------------------------------------------------
