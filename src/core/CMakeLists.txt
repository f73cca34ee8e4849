add_library(phasespace_core STATIC bounded_read.cpp message.cpp parallel.cpp process.cpp sha256.cpp stop.cpp
                                   streams.cpp)
phasespace_include_root(phasespace_core core)
target_compile_definitions(phasespace_core PUBLIC PHASESPACE_VERSION="${PROJECT_VERSION}")
target_link_libraries(phasespace_core PUBLIC phasespace_options Threads::Threads)
