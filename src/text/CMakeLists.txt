# Text, CPU side (no GL): font loading, glyph atlas, markup layout and measurement.
find_package(glm REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)  # CRC-32 of the atlas blob
# DejaVu Sans (Bitstream Vera licence, assets/fonts/LICENSE-DejaVu.txt) compiled into the binary.
set(default_font ${PROJECT_SOURCE_DIR}/assets/fonts/DejaVuSans.ttf)
phasespace_embed(phasespace_fonts fonts FILES ${default_font})
# The SDF bake and the atlas blob format (font_impl.h), shared by the run time and the generator.
find_path(STB_INCLUDE_DIR stb_truetype.h PATH_SUFFIXES stb REQUIRED)  # Debian: libstb-dev
add_library(phasespace_font_bake STATIC font_bake.cpp stb_truetype.cpp)
phasespace_include_root(phasespace_font_bake text)
target_include_directories(phasespace_font_bake SYSTEM PUBLIC ${STB_INCLUDE_DIR})
# Third-party code: keep our warnings for our files only.
set_source_files_properties(stb_truetype.cpp PROPERTIES COMPILE_OPTIONS "-w")
target_link_libraries(phasespace_font_bake PUBLIC phasespace_io glm::glm Threads::Threads
                      PRIVATE PkgConfig::LIBDEFLATE)
# Its atlas is baked at build time by the same code (bake_atlas.cpp) and compiled in too, so
# that no process spends its start-up baking it (Font::load_default reads the blob).
add_executable(phasespace_bake_atlas bake_atlas.cpp)
target_link_libraries(phasespace_bake_atlas PRIVATE phasespace_font_bake)
set(default_atlas ${CMAKE_CURRENT_BINARY_DIR}/DejaVuSans.atlas)
add_custom_command(
  OUTPUT ${default_atlas}
  COMMAND phasespace_bake_atlas ${default_font} ${default_atlas}
  DEPENDS phasespace_bake_atlas ${default_font}
  COMMENT "Baking the font atlas of DejaVuSans.ttf"
  VERBATIM)
phasespace_embed(phasespace_font_atlas font_atlas FILES ${default_atlas})
add_library(phasespace_text STATIC font.cpp)
phasespace_include_root(phasespace_text text)
target_link_libraries(phasespace_text PUBLIC phasespace_io phasespace_font_bake glm::glm
                      PRIVATE phasespace_fonts phasespace_font_atlas)
