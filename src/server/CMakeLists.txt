# `phasespace serve`: the local web server (cpp-httplib, Debian's libcpp-httplib-dev: a shared
# library built with OpenSSL, zlib and brotli support, whose pkg-config flags must be used as
# given) in front of the session layer, and the page it serves (assets/web, compiled in).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib>=0.11)
find_package(nlohmann_json 3.10 REQUIRED)
phasespace_embed(phasespace_web web FILES
  ${PROJECT_SOURCE_DIR}/assets/web/index.html
  ${PROJECT_SOURCE_DIR}/assets/web/app.js
  ${PROJECT_SOURCE_DIR}/assets/web/app.css
)
add_library(phasespace_server STATIC
  render_pool.cpp
  requests.cpp
  server.cpp
)
phasespace_include_root(phasespace_server server)
target_link_libraries(phasespace_server PUBLIC phasespace_session
                      PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json phasespace_web)
