find_package(glm REQUIRED)
find_package(PkgConfig REQUIRED)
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
  ${PROJECT_SOURCE_DIR}/shaders/image.vert
  ${PROJECT_SOURCE_DIR}/shaders/image.frag
)

add_library(phasespace_render STATIC
  backend.cpp
  gl_context.cpp
  gl_loader.cpp
  gl_objects.cpp
  shader_library.cpp
  path.cpp
  draw_list.cpp
  canvas_programs.cpp
  layer.cpp
  canvas.cpp
  targets.cpp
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
phasespace_include_root(phasespace_render render)
target_link_libraries(phasespace_render PUBLIC phasespace_io phasespace_text glm::glm PRIVATE phasespace_glad
                      phasespace_shaders)
# The CPU line path's pixel loops vectorise only when sqrt need not set errno (never read).
set_source_files_properties(cpu_lines.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)

# ---------------------------------------------------------------------------------------------
# The vector back end (vector.h): the Canvas's draw list through cairo onto PDF and SVG pages,
# with the font's outlines through cairo-ft (FreeType). A library of its own in this layer, so
# that only what writes vector figures links cairo.
# ---------------------------------------------------------------------------------------------
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-pdf cairo-svg cairo-ft freetype2)
add_library(phasespace_render_vector STATIC vector.cpp)
target_link_libraries(phasespace_render_vector PUBLIC phasespace_render PRIVATE PkgConfig::CAIRO)
