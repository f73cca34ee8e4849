# ---------------------------------------------------------------------------------------------
# Text, CPU side (no GL): font loading, glyph atlas, markup layout and measurement.
# ---------------------------------------------------------------------------------------------
find_package(glm REQUIRED)
# DejaVu Sans (Bitstream Vera licence, assets/fonts/LICENSE-DejaVu.txt) compiled into the binary.
phasespace_embed(phasespace_fonts fonts FILES ${PROJECT_SOURCE_DIR}/assets/fonts/DejaVuSans.ttf)
add_library(phasespace_text STATIC
  font.cpp
)
target_link_libraries(phasespace_text PUBLIC phasespace_io glm::glm PRIVATE phasespace_fonts)


# ---------------------------------------------------------------------------------------------
# GL: context backends (OSMesa, EGL), loader, RAII objects, shaders, Canvas, readback.
# ---------------------------------------------------------------------------------------------
