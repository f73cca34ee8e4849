# Debian's toml++ 3.3 is a compiled shared library: its imported target links libtomlplusplus.so
# and defines TOML_HEADER_ONLY=0 TOML_SHARED_LIB=1, so no implementation file is compiled here.
find_package(tomlplusplus 3.3 REQUIRED)

add_library(phasespace_scene STATIC
  parse.cpp
  scene.cpp
  write.cpp
)
target_link_libraries(phasespace_scene PUBLIC phasespace_sim PRIVATE tomlplusplus::tomlplusplus)
