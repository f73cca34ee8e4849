# Debian's toml++ 3.3 is a compiled shared library: its imported target links libtomlplusplus.so
# and defines TOML_HEADER_ONLY=0 TOML_SHARED_LIB=1, so no implementation file is compiled here.
find_package(tomlplusplus 3.3 REQUIRED)

add_library(phasespace_scene STATIC
  parse.cpp
  scene.cpp
  toml_guard.cpp
  write.cpp
)
if(PHASESPACE_FUZZ)
  # The fuzz build compiles toml++ from the same Debian headers in header-only mode, so that its
  # lexer is instrumented too (coverage guides the fuzzer into the parser; ASan checks it).
  get_target_property(PHASESPACE_TOML_INCLUDE tomlplusplus::tomlplusplus
                      INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(phasespace_scene SYSTEM PRIVATE ${PHASESPACE_TOML_INCLUDE})
  target_compile_definitions(phasespace_scene PRIVATE TOML_HEADER_ONLY=1)
  target_link_libraries(phasespace_scene PUBLIC phasespace_sim)
else()
  target_link_libraries(phasespace_scene PUBLIC phasespace_sim PRIVATE tomlplusplus::tomlplusplus)
endif()
