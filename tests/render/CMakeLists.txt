# tests of src/render
# Mesa's libOSMesa leaks a little per context; suppressed for Mesa only (see the file).
set(render_lsan LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan-mesa.supp:print_suppressions=0)
phasespace_add_test(render_tests
  SOURCES canvas_test.cpp canvas_layer_test.cpp context_test.cpp cpu_lines_test.cpp gl_objects_test.cpp
          path_test.cpp text_draw_test.cpp
  LIBRARIES phasespace_render phasespace_glad
  ENVIRONMENT ${render_lsan})
# The build-time font atlas blob against a run-time bake (CPU only).
phasespace_add_test(phasespace_font_atlas_tests
  SOURCES font_atlas_test.cpp
  LIBRARIES phasespace_text phasespace_fonts phasespace_font_atlas)
# The atlas generator's errors: bad usage (exit 2), a file that is not a font (exit 1, named,
# no output left).
add_test(NAME phasespace_bake_atlas_usage
         COMMAND sh -c "\"$1\" 2>&1; echo \"exit $?\"" sh $<TARGET_FILE:phasespace_bake_atlas>)
set_tests_properties(phasespace_bake_atlas_usage PROPERTIES
  PASS_REGULAR_EXPRESSION "^usage: phasespace_bake_atlas FONT.ttf OUTPUT.atlas\nexit 2\n$")
add_test(NAME phasespace_bake_atlas_not_a_font
         COMMAND sh -c "\"$1\" \"$2\" \"$3\" 2>&1; echo \"exit $?\"; test -e \"$3\" && echo written" sh
                 $<TARGET_FILE:phasespace_bake_atlas> ${PROJECT_SOURCE_DIR}/assets/fonts/LICENSE-DejaVu.txt
                 ${CMAKE_CURRENT_BINARY_DIR}/not-a-font.atlas)
set_tests_properties(phasespace_bake_atlas_not_a_font PROPERTIES
  PASS_REGULAR_EXPRESSION "^phasespace_bake_atlas: error: cannot load font '[^']*LICENSE-DejaVu.txt': not a usable TrueType font\nexit 1\n$")

# The `phasespace info` fingerprint, per backend, and its one-line error for a bad shader dir.
foreach(backend osmesa egl)
  add_test(NAME phasespace_info_${backend}
           COMMAND phasespace info --backend ${backend} --samples 4)
  set_tests_properties(phasespace_info_${backend} PROPERTIES ENVIRONMENT ${render_lsan}
    PASS_REGULAR_EXPRESSION
    "phasespace +[0-9.]+\nbackend +${backend}\nGL_VERSION +4\\.5[^\n]*\nGL_RENDERER +[^\n]+\nGLSL +4\\.50\nmax samples +[4-9]\nmax size +16384[^\n]*\nsamples +4\n")
endforeach()
add_test(NAME phasespace_info_missing_shader_dir COMMAND phasespace info)
set_tests_properties(phasespace_info_missing_shader_dir PROPERTIES
  ENVIRONMENT "PHASESPACE_SHADER_DIR=/nonexistent-shader-dir;${render_lsan}"
  PASS_REGULAR_EXPRESSION "^phasespace: error: \\$PHASESPACE_SHADER_DIR /nonexistent-shader-dir: no such folder\n$")

# libGL must never be linked: before libOSMesa it turns every GL call into a silent no-op.
add_test(NAME phasespace_links_no_libGL
         COMMAND sh -c "! readelf -d \"$1\" | grep -E 'NEEDED.*\\[lib(GL|GLX|OpenGL)\\.so'"
                 sh $<TARGET_FILE:phasespace>)

# The vector back end against the GL canvas (pages rasterised by pdftocairo, poppler-utils).
phasespace_add_test(phasespace_vector_tests
  SOURCES vector_test.cpp
  LIBRARIES phasespace_render_vector phasespace_compare phasespace_io
  ENVIRONMENT ${render_lsan})
