# An interactive session (one scene, its runs and one canvas kept alive) and its command language.
find_package(nlohmann_json 3.10 REQUIRED)
add_library(phasespace_session STATIC
  session.cpp
  session_commands.cpp
)
phasespace_include_root(phasespace_session session)
target_link_libraries(phasespace_session PUBLIC phasespace_figure phasespace_animation
                      PRIVATE nlohmann_json::nlohmann_json)
