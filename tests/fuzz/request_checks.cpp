#include "request_checks.h"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "fuzz_checks.h"
#include "server/requests.h"

namespace phasespace::fuzz {
namespace {

void require(bool ok, const std::string& what) {
    if (!ok) throw PropertyViolation(what);
}

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

}  // namespace

void check_request(std::string_view text) {
    std::vector<std::string_view> fields;
    for (int i = 0; i < 4; ++i) {
        const std::size_t nl = text.find('\n');
        fields.push_back(text.substr(0, nl));
        text = nl == std::string_view::npos ? std::string_view() : text.substr(nl + 1);
    }
    const std::string_view host = fields[0], origin = fields[1], cookie = fields[2];
    const std::string message(fields[3]);
    for (const char* bind : {"127.0.0.1", "0.0.0.0", "lab.example"}) {
        const server::Authority a = server::authority_for(bind, 8717);
        if (server::host_allowed(a, host)) {
            std::string_view h = host;
            while (!h.empty() && (h.back() == ' ' || h.back() == '\t')) h.remove_suffix(1);
            require(h.ends_with(":8717"),
                    "an accepted Host without the port: " + std::string(host));
        }
        if (server::origin_allowed(a, origin, host) && !origin.empty()) {
            std::string_view o = origin;
            while (!o.empty() && (o.front() == ' ' || o.front() == '\t')) o.remove_prefix(1);
            while (!o.empty() && (o.back() == ' ' || o.back() == '\t')) o.remove_suffix(1);
            require(o.empty() || (lower(o.substr(0, 7)) == "http://" &&
                                  server::host_allowed(a, o.substr(7))),
                    "an accepted Origin that is not http:// + a host: " + std::string(origin));
        }
    }
    if (const auto v = server::cookie_value(cookie, server::kTokenCookie)) {
        require(cookie.find(*v) != std::string_view::npos && v->find(';') == std::string::npos,
                "a cookie value that is not a part of the header");
    }
    const server::Located l = server::locate(message, "fuzz.toml");
    require(l.line >= 0 && l.column >= 0, "a negative location");
    if (l.line > 0) {
        const std::string prefix =
            "fuzz.toml:" + std::to_string(l.line) + ":" + std::to_string(l.column) + ":";
        require(message.starts_with(prefix) || message.starts_with("fuzz.toml:"),
                "a location not at the message's start");
    }
    const auto [line, column] = server::key_location(text, "output");
    const auto lines = 1 + std::count(text.begin(), text.end(), '\n');
    require((line == 0 && column == 0) || (line >= 1 && line <= lines && column >= 1),
            "a key location outside the text");
    const nlohmann::json e = nlohmann::json::parse(server::json_error(message), nullptr, false);
    require(e.is_object() && e.contains("error") && e["error"].is_string(),
            "json_error is not a JSON error object");
    const nlohmann::json body = nlohmann::json::parse(text, nullptr, false);
    if (body.is_object()) {
        for (const auto& [key, value] : body.items()) {
            bool refused = false;
            try {
                server::refuse_file_key(key);
            } catch (const InvalidInput&) {
                refused = true;
            }
            std::string k = lower(key);
            while (!k.empty() && (k.back() == ' ' || k.back() == '\t')) k.pop_back();
            while (!k.empty() && (k.front() == ' ' || k.front() == '\t')) k.erase(0, 1);
            if (k == "output" || k.ends_with(".output"))
                require(refused, "a file key accepted: " + key);
        }
    }
}

}  // namespace phasespace::fuzz
