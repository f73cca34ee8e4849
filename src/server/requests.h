#pragma once
// The server layer owns `phasespace serve`: a local web server (cpp-httplib) in front of the
// session layer's scene state and the figure pipeline. It may use every layer up to session;
// only app is above it. This header: the request checks, pure functions of the request's
// text (tested and fuzzed without a socket).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace phasespace::server {

/// The most bytes a request body may have (1 MiB); a longer one is refused with 413.
inline constexpr std::size_t kMaxBody = std::size_t{1} << 20;
/// The cookie that carries the access token after the first visit.
inline constexpr std::string_view kTokenCookie = "phasespace_token";

/// Which Host and Origin headers name this server: the host names a browser may use for it and
/// its port. `any_host` (bound to 0.0.0.0 or ::) accepts every Host; then Origin must name the
/// same host as Host.
struct Authority {
    std::vector<std::string> hosts;  ///< "127.0.0.1", "localhost", "[::1]", the --host value
    int port = 0;
    bool any_host = false;
};

/// The host names a server bound to `bind_host` answers to (loopback names, and the bound name
/// itself), at `port`.
Authority authority_for(std::string_view bind_host, int port);

/// True when `host_header` ("127.0.0.1:8717") names the server (DNS rebinding: a page of
/// another site resolved to 127.0.0.1 sends its own name).
bool host_allowed(const Authority& authority, std::string_view host_header);

/// True when `origin` is empty (no Origin header: not a cross-site request) or is
/// "http://" + a host the server answers to + ":" + its port, and, for an any-host server,
/// the same authority as `host_header`.
bool origin_allowed(const Authority& authority, std::string_view origin,
                    std::string_view host_header);

/// The value of cookie `name` in a Cookie header ("a=1; phasespace_token=abc"), if present.
std::optional<std::string> cookie_value(std::string_view cookie_header, std::string_view name);

/// Compares an offered token with the server's in time independent of where they differ.
bool token_matches(std::string_view offered, std::string_view token);

/// A fresh access token: 32 hex digits from the system's random source.
std::string make_token();

/// An error message with its location: "file:line:column: ..." split into line and column (0
/// when the message has none for `source`).
struct Located {
    std::string message;
    int line = 0, column = 0;
};
Located locate(const std::string& message, std::string_view source);

/// The one-line JSON body of an error reply: {"ok":false,"error":MESSAGE[,"line":L,"column":C]}.
std::string json_error(const std::string& message, int line = 0, int column = 0);

/// Throws InvalidInput when `key` (a `set` key from the page) names a file: figure.output.
void refuse_file_key(std::string_view key);

/// The 1-based line and column of the first key `key` ("output") in TOML `text`, {0, 0} when
/// it has none.
std::pair<int, int> key_location(std::string_view text, std::string_view key);

/// A name a saved file may have (--allow-save): 1-64 characters of [A-Za-z0-9_-].
bool valid_save_name(std::string_view name);

}  // namespace phasespace::server
