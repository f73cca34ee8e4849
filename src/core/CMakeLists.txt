add_library(phasespace_core INTERFACE)
phasespace_include_root(phasespace_core core)
target_compile_definitions(phasespace_core INTERFACE
  PHASESPACE_VERSION="${PROJECT_VERSION}")
target_link_libraries(phasespace_core INTERFACE phasespace_options Threads::Threads)
