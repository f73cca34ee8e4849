#pragma once
// `phasespace serve`: the renderer behind a local web page (see assets/docs/serve.md). Every
// request needs the access token (query `token`, header X-Phasespace-Token, or the cookie the
// first visit sets), a Host and Origin naming this server, and a body of at most 1 MiB; a bad
// request is a JSON error and never ends the server. Each client (a page) has its own scene
// state (a session::Session); renders run on a bounded pool of GL contexts.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "figure/render.h"
#include "render/backend.h"

namespace phasespace::server {

/// A scene the page can start from.
struct SceneSource {
    std::string name;              ///< shown in the page ("five-schemes")
    std::string text;              ///< its TOML
    std::filesystem::path source;  ///< named in messages
};

struct ServeOptions {
    std::string host = "127.0.0.1";  ///< bind address; other than loopback: app warns
    int port = 8717;                 ///< 0: any free port (see Server::port())
    std::string token;               ///< empty: a fresh random one
    std::vector<SceneSource> scenes;
    std::vector<std::string> overrides;  ///< --set / --budget, applied to every scene
    std::filesystem::path allow_save;    ///< empty: the server writes nothing
    render::Backend backend = render::Backend::auto_;
    figure::RenderOverrides render;  ///< --font, --shader-dir (never from the page)
    int contexts = 2;                ///< render contexts (worker threads)
    std::size_t max_clients = 32;    ///< the least recently used client goes beyond this
};

class Server {
  public:
    /// Binds the socket (throws Error naming host:port when it cannot) and starts serving on
    /// background threads. Throws InvalidInput for a scene that does not parse.
    explicit Server(ServeOptions options);
    /// Stops serving and joins every thread.
    ~Server();
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    /// The port it listens on.
    int port() const;
    /// The access token.
    const std::string& token() const;
    /// "http://HOST:PORT/?token=TOKEN", the one URL to open.
    std::string url() const;
    /// Stops accepting requests (idempotent); the destructor does it too.
    void stop();

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace phasespace::server
