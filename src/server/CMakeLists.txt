# `phasespace serve`: the local web server (cpp-httplib, Debian's libcpp-httplib-dev: a shared
# library built with OpenSSL, zlib and brotli support, whose pkg-config flags must be used as
# given) in front of the session layer, and the page it serves (assets/web, compiled in).
find_package(nlohmann_json 3.10 REQUIRED)
# The request checks (Host, Origin, cookie, token, error locations) without the HTTP library:
# the fuzz build takes only these.
add_library(phasespace_server_requests STATIC requests.cpp)
phasespace_include_root(phasespace_server_requests server)
target_link_libraries(phasespace_server_requests PUBLIC phasespace_core
                      PRIVATE nlohmann_json::nlohmann_json)
if(PHASESPACE_FUZZ)
  return()
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib>=0.11)
phasespace_embed(phasespace_web web FILES
  ${PROJECT_SOURCE_DIR}/assets/web/index.html
  ${PROJECT_SOURCE_DIR}/assets/web/app.js
  ${PROJECT_SOURCE_DIR}/assets/web/app.css
)
add_library(phasespace_server STATIC
  render_pool.cpp
  server.cpp
)
phasespace_include_root(phasespace_server server)
target_link_libraries(phasespace_server PUBLIC phasespace_session phasespace_server_requests
                      PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json phasespace_web
                              phasespace_golden)
