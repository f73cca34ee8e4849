#pragma once
// What `serve` and `golden review` share over httplib: binding the address, and the access
// checks every request passes.

#include <httplib.h>

#include <string>

#include "core/error.h"
#include "server/requests.h"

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

/// The checks every request passes before its route: the Host header names this server
/// (`authority`), the Origin is this server's or absent, and the access token comes in the
/// query (which then sets the cookie), the X-Phasespace-Token header or the cookie. Returns why
/// the request is refused (a 403), "" when it may go on; `printed_by` names the command whose
/// URL carries the token.
inline std::string refused_access(const httplib::Request& req, httplib::Response& res,
                                  const Authority& authority, const std::string& token,
                                  const std::string& printed_by) {
    const std::string host = req.get_header_value("Host");
    if (!host_allowed(authority, host)) return "the Host header does not name this server";
    if (!origin_allowed(authority, req.get_header_value("Origin"), host))
        return "cross-origin request refused";
    const std::string query = req.get_param_value("token");
    const std::string header = req.get_header_value("X-Phasespace-Token");
    const std::string cookie =
        cookie_value(req.get_header_value("Cookie"), kTokenCookie).value_or("");
    if (token_matches(query, token)) {
        res.set_header("Set-Cookie", std::string(kTokenCookie) + "=" + token +
                                         "; Path=/; HttpOnly; SameSite=Strict");
    } else if (!token_matches(header, token) && !token_matches(cookie, token)) {
        return "access token missing or wrong: open the URL " + printed_by + " printed";
    }
    return "";
}

}  // namespace phasespace::server
