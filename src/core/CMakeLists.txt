add_library(phasespace_core STATIC bounded_read.cpp message.cpp parallel.cpp process.cpp sha256.cpp stop.cpp
                                   streams.cpp)
phasespace_include_root(phasespace_core core)
target_compile_definitions(phasespace_core PUBLIC PHASESPACE_VERSION="${PROJECT_VERSION}")
# the warning and code-generation flags stay in this build: an installed consumer has its own
target_link_libraries(phasespace_core PUBLIC $<BUILD_INTERFACE:phasespace_options>
                      Threads::Threads)
