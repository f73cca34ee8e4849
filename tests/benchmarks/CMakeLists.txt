# phasespace_bench: Google Benchmark executable (run by hand, never by ctest):
#   build/release/bin/phasespace_bench [--benchmark_filter=REGEX]
add_executable(phasespace_bench
  bench_main.cpp
  sim_bench.cpp
  png_bench.cpp
  render_bench.cpp
  figure_bench.cpp
  compare_bench.cpp
  interactive_bench.cpp
  animate_bench.cpp
  density_bench.cpp
)
target_link_libraries(phasespace_bench PRIVATE phasespace_sim phasespace_analysis phasespace_io
                      phasespace_render phasespace_plot phasespace_compare phasespace_app
                      benchmark::benchmark)
# png_bench.cpp compiles a private copy of stock stb_image_write to compare the encoder with.
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
target_include_directories(phasespace_bench SYSTEM PRIVATE ${STB_INCLUDE_DIR})
set_target_properties(phasespace_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_definitions(phasespace_bench PRIVATE PHASESPACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
