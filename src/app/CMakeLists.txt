phasespace_embed(phasespace_scenes scenes FILES
  ${PROJECT_SOURCE_DIR}/assets/scenes/phase-plane.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/five-schemes.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/explicit-implicit.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/symplectic-ellipse.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/symplectic-limit.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/phase-area.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/energy.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/positions.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/stability.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/stability-sweep.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/eigenvalues.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/convergence.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/damped.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/ensemble.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/duffing-double-well.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/pendulum.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/van-der-pol.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/driven-damped.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/stiff-spring.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/euler-spirals-animation.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/phase-area-animation.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/rk4-heun-animation.toml
)

# The subcommands' building blocks as a library, so tests can drive them.
add_library(phasespace_app STATIC
  animate.cpp
  density_counts.cpp
  force_options.cpp
  options.cpp
  render.cpp
  render_options.cpp
  render_watch.cpp
  sample_output.cpp
  simulate.cpp
)
phasespace_include_root(phasespace_app app)
target_link_libraries(phasespace_app PUBLIC phasespace_session phasespace_animation
                      phasespace_figure phasespace_golden phasespace_compare CLI11::CLI11)
find_package(nlohmann_json 3.10 REQUIRED)
target_link_libraries(phasespace_app PRIVATE nlohmann_json::nlohmann_json)

# The commands that do not serve HTTP, compiled once for both executables.
add_library(phasespace_commands OBJECT
  compare.cpp
  demo.cpp
  info.cpp
  interactive.cpp
  merge.cpp
  schemes.cpp
)
find_package(PkgConfig REQUIRED)
pkg_check_modules(READLINE REQUIRED IMPORTED_TARGET readline)
target_link_libraries(phasespace_commands PUBLIC phasespace_app phasespace_scenes
                      nlohmann_json::nlohmann_json PkgConfig::READLINE)
# `phasespace`, and `phasespace-serve` for serve and golden review: the only one that links the
# HTTP server (app/server_binary.h); phasespace hands those two commands over to it by exec.
foreach(exe phasespace phasespace-serve)
  add_executable(${exe} main.cpp golden.cpp serve.cpp server_binary.cpp)
  target_link_libraries(${exe} PRIVATE phasespace_commands)
  set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()
target_compile_definitions(phasespace PRIVATE PHASESPACE_WITH_SERVER=0)
target_compile_definitions(phasespace-serve PRIVATE PHASESPACE_WITH_SERVER=1)
target_link_libraries(phasespace-serve PRIVATE phasespace_server)
add_dependencies(phasespace phasespace-serve)  # building phasespace gives a working serve
# The subcommands' option parsing and dispatch only: CLI11 (header-only in Debian) costs a third
# less to compile at -O1 than at -O3 in each of these files, and nothing here is a hot loop.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  foreach(target phasespace_commands phasespace phasespace-serve)
    target_compile_options(${target} PRIVATE -O1)
  endforeach()
endif()
