add_library(phasespace_core INTERFACE)
target_include_directories(phasespace_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(phasespace_core INTERFACE
  PHASESPACE_VERSION="${PROJECT_VERSION}")
target_link_libraries(phasespace_core INTERFACE phasespace_options)
