add_library(phasespace_io STATIC
  atomic_file.cpp
  image.cpp
)
target_link_libraries(phasespace_io PUBLIC phasespace_core)
