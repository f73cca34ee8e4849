#include "server/requests.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <random>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/message.h"

namespace phasespace::server {
namespace {

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

std::string_view trim_view(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
}

/// "host:port" split at the last ':' outside brackets; port -1 when there is none or it is not
/// a number.
std::pair<std::string, int> split_authority(std::string_view authority) {
    const std::size_t bracket = authority.rfind(']');
    const std::size_t colon = authority.rfind(':');
    if (colon == std::string_view::npos || (bracket != std::string_view::npos && colon < bracket))
        return {lower(authority), -1};
    const std::string_view digits = authority.substr(colon + 1);
    int port = -1;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
    if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty() ||
        (digits.size() > 1 && digits.front() == '0'))
        port = -1;  // only the port as a browser writes it: no sign, no leading zero
    return {lower(authority.substr(0, colon)), port};
}

bool names_server(const Authority& a, std::string_view authority) {
    const auto [host, port] = split_authority(authority);
    if (port != a.port || host.empty()) return false;
    if (a.any_host) return true;
    return std::find(a.hosts.begin(), a.hosts.end(), host) != a.hosts.end();
}

}  // namespace

Authority authority_for(std::string_view bind_host, int port) {
    Authority a;
    a.port = port;
    a.hosts = {"127.0.0.1", "localhost", "[::1]"};
    const std::string host = lower(bind_host);
    a.any_host = host == "0.0.0.0" || host == "::" || host == "[::]";
    if (!a.any_host && std::find(a.hosts.begin(), a.hosts.end(), host) == a.hosts.end()) {
        a.hosts.push_back(host.find(':') != std::string::npos && !host.starts_with("[")
                              ? "[" + host + "]"
                              : host);
    }
    return a;
}

bool host_allowed(const Authority& authority, std::string_view host_header) {
    return names_server(authority, trim_view(host_header));
}

bool origin_allowed(const Authority& authority, std::string_view origin,
                    std::string_view host_header) {
    origin = trim_view(origin);
    if (origin.empty()) return true;
    constexpr std::string_view scheme = "http://";
    if (!lower(origin.substr(0, scheme.size())).starts_with(scheme)) return false;
    const std::string_view rest = origin.substr(scheme.size());
    if (rest.find('/') != std::string_view::npos) return false;
    if (!names_server(authority, rest)) return false;
    return !authority.any_host || lower(rest) == lower(trim_view(host_header));
}

std::optional<std::string> cookie_value(std::string_view cookie_header, std::string_view name) {
    while (!cookie_header.empty()) {
        const std::size_t semi = cookie_header.find(';');
        const std::string_view pair = trim_view(cookie_header.substr(0, semi));
        const std::size_t eq = pair.find('=');
        if (eq != std::string_view::npos && trim_view(pair.substr(0, eq)) == name)
            return std::string(trim_view(pair.substr(eq + 1)));
        if (semi == std::string_view::npos) break;
        cookie_header.remove_prefix(semi + 1);
    }
    return std::nullopt;
}

bool token_matches(std::string_view offered, std::string_view token) {
    if (token.empty() || offered.size() != token.size()) return false;
    unsigned diff = 0;
    for (std::size_t i = 0; i < token.size(); ++i)
        diff |= static_cast<unsigned>(static_cast<unsigned char>(offered[i]) ^
                                      static_cast<unsigned char>(token[i]));
    return diff == 0;
}

std::string make_token() {
    std::random_device random("/dev/urandom");
    constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    for (int i = 0; i < 4; ++i) {
        std::uint32_t word = random();
        for (int j = 0; j < 8; ++j, word >>= 4) out += kHex[word & 15];
    }
    return out;
}

Located locate(const std::string& message, std::string_view source) {
    Located out{message, 0, 0};
    const std::string prefix = std::string(source) + ":";
    if (!message.starts_with(prefix)) return out;
    std::size_t at = prefix.size();
    int numbers[2] = {0, 0};
    for (int& n : numbers) {
        const char* begin = message.data() + at;
        const char* end = message.data() + message.size();
        // Digits only: from_chars takes a leading '-', and "x.toml:-2:5:" is no location.
        if (begin == end || *begin < '0' || *begin > '9') return out;
        const auto [stop, ec] = std::from_chars(begin, end, n);
        if (ec != std::errc() || stop == end || *stop != ':') return out;
        at = static_cast<std::size_t>(stop - message.data()) + 1;
    }
    out.line = numbers[0];
    out.column = numbers[1];
    return out;
}

std::string json_error(const std::string& message, int line, int column) {
    nlohmann::json j = {{"ok", false}, {"error", core::bounded_line(message)}};
    if (line > 0) {
        j["line"] = line;
        j["column"] = column;
    }
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void refuse_file_key(std::string_view key) {
    const std::string k = lower(trim_view(key));
    if (k == "figure.output" || k.ends_with(".output") || k == "output")
        throw InvalidInput("set " + std::string(trim_view(key)) +
                           ": the page cannot name files (figure.output)");
}

std::pair<int, int> key_location(std::string_view text, std::string_view key) {
    int line = 1;
    std::size_t start = 0;
    while (start <= text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string_view::npos) end = text.size();
        const std::string_view row = text.substr(start, end - start);
        const std::size_t first = row.find_first_not_of(" \t");
        if (first != std::string_view::npos && row.substr(first).starts_with(key)) {
            const std::string_view after = trim_view(row.substr(first + key.size()));
            if (after.starts_with("=")) return {line, static_cast<int>(first) + 1};
        }
        if (end == text.size()) break;
        start = end + 1;
        ++line;
    }
    return {0, 0};
}

bool valid_save_name(std::string_view name) {
    return !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
}

}  // namespace phasespace::server
