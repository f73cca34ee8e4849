add_executable(phasespace
  main.cpp
  simulate.cpp
  schemes.cpp
  demo.cpp
  options.cpp
  info.cpp
  render_options.cpp
)
target_link_libraries(phasespace PRIVATE phasespace_sim phasespace_analysis phasespace_io
                      phasespace_render CLI11::CLI11)
set_target_properties(phasespace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
