# ---------------------------------------------------------------------------------------------
# Text, CPU side (no GL): font loading, glyph atlas, markup layout and measurement.
# ---------------------------------------------------------------------------------------------
find_package(glm REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)  # CRC-32 of the atlas blob
# DejaVu Sans (Bitstream Vera licence, assets/fonts/LICENSE-DejaVu.txt) compiled into the binary.
set(default_font ${PROJECT_SOURCE_DIR}/assets/fonts/DejaVuSans.ttf)
phasespace_embed(phasespace_fonts fonts FILES ${default_font})
# The SDF bake and the atlas blob format (font_impl.h), shared by the run time and the generator.
add_library(phasespace_font_bake STATIC font_bake.cpp)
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
add_library(phasespace_text STATIC
  font.cpp
)
target_link_libraries(phasespace_text PUBLIC phasespace_io phasespace_font_bake glm::glm
                      PRIVATE phasespace_fonts phasespace_font_atlas)


# ---------------------------------------------------------------------------------------------
# GL: context backends (OSMesa, EGL), loader, RAII objects, shaders, Canvas, readback.
# ---------------------------------------------------------------------------------------------
# The GL loader is generated at build time by glad 2 (Debian python3-glad) into the build tree,
# as a multi-context ("mx") loader: every GlContext owns its own function table, so an OSMesa
# and an EGL context can live in one process. It is never linked against libGL (OpenGL::GL):
# with libGL first in the link line every GL call under OSMesa is a silent no-op.
find_program(PHASESPACE_GLAD glad REQUIRED)
# Each backend is built if its library is found (and not switched off); OSMesa is gone from
# Mesa 25.1 on, EGL keeps the tool working there.
option(PHASESPACE_OSMESA "Build the OSMesa context backend if libOSMesa is found" ON)
option(PHASESPACE_EGL "Build the EGL (surfaceless) context backend if libEGL is found" ON)
find_package(PkgConfig REQUIRED)
if(PHASESPACE_OSMESA)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
endif()
if(PHASESPACE_EGL)
  pkg_check_modules(EGL IMPORTED_TARGET egl)
endif()
if(NOT OSMESA_FOUND AND NOT EGL_FOUND)
  message(FATAL_ERROR "phasespace_render needs OSMesa or EGL: neither pkg-config module 'osmesa' "
                      "nor 'egl' was found or enabled (Debian: apt-get install libosmesa6-dev "
                      "libegl-dev; options PHASESPACE_OSMESA, PHASESPACE_EGL)")
endif()
set(backends)
if(OSMESA_FOUND)
  list(APPEND backends OSMesa)
endif()
if(EGL_FOUND)
  list(APPEND backends EGL)
endif()
message(STATUS "phasespace GL backends: ${backends}")

set(glad_dir ${CMAKE_CURRENT_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${glad_dir}/src/gl.c ${glad_dir}/include/glad/gl.h ${glad_dir}/include/KHR/khrplatform.h
  COMMAND ${PHASESPACE_GLAD} --quiet --reproducible --api gl:core=4.5 --extensions=
          --out-path ${glad_dir} c --mx
  COMMENT "Generating the GL 4.5 core loader with glad"
  VERBATIM)
# Generated code: compiled without the project's warning flags.
add_library(phasespace_glad STATIC ${glad_dir}/src/gl.c)
target_include_directories(phasespace_glad SYSTEM PUBLIC ${glad_dir}/include)

phasespace_embed(phasespace_shaders shaders FILES
  ${PROJECT_SOURCE_DIR}/shaders/polyline.vert
  ${PROJECT_SOURCE_DIR}/shaders/polyline.geom
  ${PROJECT_SOURCE_DIR}/shaders/polyline.frag
  ${PROJECT_SOURCE_DIR}/shaders/marker.vert
  ${PROJECT_SOURCE_DIR}/shaders/marker.geom
  ${PROJECT_SOURCE_DIR}/shaders/marker.frag
  ${PROJECT_SOURCE_DIR}/shaders/fill.vert
  ${PROJECT_SOURCE_DIR}/shaders/fill.frag
  ${PROJECT_SOURCE_DIR}/shaders/text.vert
  ${PROJECT_SOURCE_DIR}/shaders/text.frag
)

add_library(phasespace_render STATIC
  backend.cpp
  gl_context.cpp
  gl_loader.cpp
  gl_objects.cpp
  shader_library.cpp
  canvas.cpp
  cpu_lines.cpp
)
# The backend libraries are found here for their headers but not linked: they are opened with
# dlopen on the first context (backend.cpp), so that commands which never render (compare,
# simulate, ...) do not load libOSMesa and the libLLVM it pulls in.
target_link_libraries(phasespace_render PRIVATE ${CMAKE_DL_LIBS})
# Except under the sanitizers: LeakSanitizer's thread tracer crashes (SIGSEGV) on the dynamic
# TLS of threads that a dlopen'ed Mesa starts, so there the libraries are linked and loaded at
# start-up, and the dlopen in backend.cpp finds them already loaded.
if(PHASESPACE_SANITIZE)
  if(OSMESA_FOUND)
    target_link_libraries(phasespace_render PRIVATE PkgConfig::OSMESA)
  endif()
  if(EGL_FOUND)
    target_link_libraries(phasespace_render PRIVATE PkgConfig::EGL)
  endif()
endif()
if(OSMESA_FOUND)
  target_sources(phasespace_render PRIVATE osmesa_context.cpp)
  target_include_directories(phasespace_render SYSTEM PRIVATE ${OSMESA_INCLUDE_DIRS})
  target_compile_options(phasespace_render PRIVATE ${OSMESA_CFLAGS_OTHER})
  target_compile_definitions(phasespace_render PRIVATE PHASESPACE_HAVE_OSMESA=1)
endif()
if(EGL_FOUND)
  target_sources(phasespace_render PRIVATE egl_context.cpp)
  target_include_directories(phasespace_render SYSTEM PRIVATE ${EGL_INCLUDE_DIRS})
  target_compile_options(phasespace_render PRIVATE ${EGL_CFLAGS_OTHER})
  target_compile_definitions(phasespace_render PRIVATE PHASESPACE_HAVE_EGL=1)
endif()
target_link_libraries(phasespace_render PUBLIC phasespace_io phasespace_text glm::glm PRIVATE phasespace_glad
                      phasespace_shaders)
# The CPU line path's pixel loops vectorise only when sqrt need not set errno (never read).
set_source_files_properties(cpu_lines.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
