# TOML helpers shared by scene files and golden manifests: the lexical guard in front of toml++,
# literals for writing, and toml++ itself behind one include (toml/include.h).
add_library(phasespace_toml STATIC guard.cpp)
phasespace_include_root(phasespace_toml toml)
target_link_libraries(phasespace_toml PUBLIC phasespace_core)
if(PHASESPACE_FUZZ)
  # The fuzz build compiles toml++ from the same Debian headers in header-only mode, so that its
  # lexer is instrumented too (coverage guides the fuzzer into the parser; ASan checks it).
  find_package(tomlplusplus 3.3 REQUIRED)
  get_target_property(PHASESPACE_TOML_INCLUDE tomlplusplus::tomlplusplus
                      INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(phasespace_toml SYSTEM PUBLIC ${PHASESPACE_TOML_INCLUDE})
  target_compile_definitions(phasespace_toml PUBLIC TOML_HEADER_ONLY=1)
else()
  # Debian's toml++ 3.3 is a compiled shared library: its imported target links
  # libtomlplusplus.so and defines TOML_HEADER_ONLY=0 TOML_SHARED_LIB=1.
  find_package(tomlplusplus 3.3 REQUIRED)
  target_link_libraries(phasespace_toml PUBLIC tomlplusplus::tomlplusplus)
endif()
