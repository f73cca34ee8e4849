#pragma once
// Binding an httplib server to its address, for `serve` and `golden review`.

#include <httplib.h>

#include <string>

#include "core/error.h"

namespace phasespace::server {

/// Binds `http` to host:port (any free port for 0) and returns the port it listens on; throws
/// Error naming `who` ("serve: cannot listen on ...") where it cannot.
inline int bind_listener(httplib::Server& http, const std::string& host, int port,
                         const std::string& who) {
    const int asked = port;
    const bool bound =
        port == 0 ? (port = http.bind_to_any_port(host)) > 0 : http.bind_to_port(host, port);
    if (!bound) {
        throw Error(who + ": cannot listen on " + host + ":" + std::to_string(asked) +
                    " (in use, or not an address of this machine)");
    }
    return port;
}

}  // namespace phasespace::server
