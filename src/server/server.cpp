#include "server/server.h"

#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/format.h"
#include "embedded/web.h"
#include "io/atomic_file.h"
#include "scene/names.h"
#include "server/render_pool.h"
#include "server/requests.h"
#include "session/session.h"
#include "session/session_commands.h"
#include "sim/registry.h"

namespace phasespace::server {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

/// A request the page got wrong: a JSON error with an HTTP status.
struct BadRequest : InvalidInput {
    BadRequest(int s, const std::string& message, int l = 0, int c = 0)
        : InvalidInput(message), status(s), line(l), column(c) {}
    int status;
    int line, column;
};

/// One page: the scene text it edits, the controls it set (KEY=VALUE, one per key, in the order
/// last set), the session they make, and its last figure.
struct Client {
    std::uint64_t id = 0;
    std::size_t scene = 0;  ///< index into ServeOptions::scenes
    std::mutex mutex;
    std::string text;
    std::vector<std::pair<std::string, std::string>> sets;
    std::unique_ptr<session::Session> session;
    std::uint64_t latest_seq = 0;  ///< the newest render asked
    std::uint64_t shown_seq = 0;   ///< the render of png
    std::vector<std::byte> png;
    std::string scene_toml;  ///< the scene file that renders png
    Clock::time_point used = Clock::now();
};

/// `name` with every character but A-Z a-z 0-9 . _ - replaced by '_': safe in a file name, a
/// header and a TOML comment.
std::string safe_name(std::string_view name) {
    std::string out(name.empty() ? "scene" : name);
    for (char& ch : out) {
        if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '_' && ch != '-')
            ch = '_';
    }
    return out;
}

std::string format_fixed(double ms) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.1f", std::max(0.0, ms));
    return buffer;
}

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

json controls_of(const scene::Scene& s) {
    const double dt = s.sim.dt.front();
    json j = {
        {"dt", dt},
        {"dt_count", s.sim.dt.size()},
        {"m", s.model.m.front()},
        {"k", s.model.k.front()},
        {"c", s.model.c.front()},
        {"q0", s.initial.q0},
        {"v0", s.initial.v0},
        {"initial", std::string(scene::kInitialKindNames.name_of(s.initial.kind))},
        {"n", s.initial.n},
        {"duration", s.sim.duration.value_or(static_cast<double>(s.sim.steps) * dt)},
        {"schemes", s.sim.schemes},
        {"theme", std::string(scene::kThemeNames.name_of(s.figure.theme))},
        {"width", s.figure.width},
        {"height", s.figure.height},
    };
    return j;
}

const json& field(const json& body, const char* name) {
    const auto it = body.find(name);
    if (it == body.end()) throw BadRequest(400, std::string("missing field \"") + name + "\"");
    return *it;
}

std::uint64_t uint_field(const json& body, const char* name) {
    const json& v = field(body, name);
    if (!v.is_number_unsigned())
        throw BadRequest(400, std::string("field \"") + name + "\": expected an integer >= 0");
    return v.get<std::uint64_t>();
}

json parse_body(const httplib::Request& req) {
    json body = json::parse(req.body, nullptr, false);
    if (body.is_discarded() || !body.is_object())
        throw BadRequest(400, "the request body is not a JSON object");
    // the page never names files: not the output, not a font, not shaders
    for (const char* key : {"output", "font", "shader_dir", "shader-dir", "path"}) {
        if (body.contains(key))
            throw BadRequest(400, std::string("field \"") + key + "\": the page cannot name files");
    }
    return body;
}

void reply_json(httplib::Response& res, int status, const json& j) {
    res.status = status;
    res.set_content(dump(j), "application/json");
}

std::string toml_value(const json& v) {
    try {
        return session::toml_of_json(dump(v));
    } catch (const Error& e) {
        throw BadRequest(400, e.what());
    }
}

}  // namespace

struct Server::Impl {
    ServeOptions options;
    std::string token;
    Authority authority;
    std::vector<std::string> outputs;  ///< each scene's own figure.output
    RenderPool pool;
    std::mutex clients_mutex;
    std::map<std::uint64_t, std::shared_ptr<Client>> clients;
    std::uint64_t next_client = 1;
    httplib::Server http;
    std::thread listener;
    std::once_flag stopped;

    explicit Impl(ServeOptions o)
        : options(std::move(o)),
          token(options.token.empty() ? make_token() : options.token),
          pool({.contexts = options.contexts,
                .max_waiting = 64,
                .backend = options.backend,
                .render = options.render}) {
        if (options.scenes.empty()) throw InvalidInput("serve: no scene to serve");
        // every scene must open as the CLI would open it
        for (const SceneSource& s : options.scenes)
            outputs.push_back(make_session(s.text, s.source, {}, {})->scene().figure.output);
        routes();
    }

    /// A session of `text` (named `source`) with the server's overrides, the page's `sets`
    /// and `extra` ("figure.width=...") applied, validated as `render --set` would.
    std::unique_ptr<session::Session> make_session(
        const std::string& text, const std::filesystem::path& source,
        const std::vector<std::pair<std::string, std::string>>& sets,
        const std::vector<std::string>& extra) const {
        session::SessionOptions so;
        so.preview.clear();  // the server writes nothing
        so.overrides = options.overrides;
        for (const auto& [k, v] : sets) so.overrides.push_back(k + "=" + v);
        so.overrides.insert(so.overrides.end(), extra.begin(), extra.end());
        so.backend = options.backend;  // it never renders: the pool's contexts do
        return std::make_unique<session::Session>(text, source, so);
    }

    std::filesystem::path page_source(const Client& c) const {
        return options.scenes[c.scene].source.filename();
    }

    std::shared_ptr<Client> client_of(std::uint64_t id) {
        const std::lock_guard lock(clients_mutex);
        const auto it = clients.find(id);
        if (it == clients.end())
            throw BadRequest(404, "unknown client " + std::to_string(id) + " (reload the page)");
        return it->second;
    }

    std::shared_ptr<Client> client_of(const httplib::Request& req) {
        const std::string v = req.get_param_value("client");
        std::uint64_t id = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), id);
        if (v.empty() || ec != std::errc() || end != v.data() + v.size())
            throw BadRequest(400, "query \"client\": expected a client id");
        return client_of(id);
    }

    /// Applies the page's edit `body` (text, set) to `c` (locked): each part validated before
    /// it replaces what was; a part that fails throws and leaves `c` as it was.
    void apply(Client& c, const json& body) {
        if (const auto it = body.find("text"); it != body.end()) {
            if (!it->is_string()) throw BadRequest(400, "field \"text\": expected a string");
            const std::string text = it->get<std::string>();
            std::unique_ptr<session::Session> s;
            try {
                s = make_session(text, page_source(c), {}, {});
            } catch (const InvalidInput& e) {
                const Located l = locate(e.what(), page_source(c).string());
                throw BadRequest(400, e.what(), l.line, l.column);
            }
            // the file's own output name is kept; another one would name a file
            if (s->scene().figure.output != origin_output(c)) {
                const auto [line, column] = key_location(text, "output");
                throw BadRequest(400,
                                 page_source(c).string() + ":" + std::to_string(line) + ":" +
                                     std::to_string(column) +
                                     ": figure.output: the page cannot name files",
                                 line, column);
            }
            c.text = text;
            c.sets.clear();
            c.session = std::move(s);
        }
        if (const auto it = body.find("set"); it != body.end()) {
            if (!it->is_object())
                throw BadRequest(400, "field \"set\": expected an object {\"KEY\": VALUE}");
            auto sets = c.sets;
            for (const auto& [key, value] : it->items()) {
                refuse_file_key(key);
                const std::string toml = toml_value(value);
                std::erase_if(sets, [&](const auto& p) { return p.first == key; });
                sets.emplace_back(key, toml);
            }
            try {
                c.session = make_session(c.text, page_source(c), sets, {});
            } catch (const InvalidInput& e) {
                throw BadRequest(400, e.what());
            }
            c.sets = std::move(sets);
        }
    }

    const std::string& origin_output(const Client& c) const { return outputs[c.scene]; }

    void new_client(const httplib::Request& req, httplib::Response& res) {
        const json body = parse_body(req);
        std::size_t index = 0;
        if (const auto it = body.find("scene"); it != body.end()) {
            if (!it->is_number_unsigned() || it->get<std::size_t>() >= options.scenes.size())
                throw BadRequest(400, "field \"scene\": expected an index below " +
                                          std::to_string(options.scenes.size()));
            index = it->get<std::size_t>();
        }
        auto c = std::make_shared<Client>();
        c->scene = index;
        c->text = options.scenes[index].text;
        c->session = make_session(c->text, page_source(*c), {}, {});
        {
            const std::lock_guard lock(clients_mutex);
            c->id = next_client++;
            while (clients.size() >= std::max<std::size_t>(options.max_clients, 1)) {
                const auto oldest = std::min_element(
                    clients.begin(), clients.end(),
                    [](const auto& a, const auto& b) { return a.second->used < b.second->used; });
                clients.erase(oldest);
            }
            clients[c->id] = c;
        }
        reply_json(res, 200,
                   {{"ok", true},
                    {"client", c->id},
                    {"name", options.scenes[index].name},
                    {"text", c->text},
                    {"controls", controls_of(c->session->scene())}});
    }

    void render(const httplib::Request& req, httplib::Response& res) {
        const json body = parse_body(req);
        const std::shared_ptr<Client> c = client_of(uint_field(body, "client"));
        const std::uint64_t seq = uint_field(body, "seq");
        const auto received = Clock::now();
        std::vector<std::string> size;
        for (const char* key : {"width", "height", "scale"}) {
            if (const auto it = body.find(key); it != body.end()) {
                if (!it->is_number())
                    throw BadRequest(400, std::string("field \"") + key + "\": expected a number");
                size.push_back(std::string("figure.") + key + "=" + toml_value(*it));
            }
        }
        scene::Scene scene;
        std::string toml;
        {
            const std::lock_guard lock(c->mutex);
            c->used = Clock::now();
            if (seq <= c->latest_seq) {
                reply_json(res, 409, {{"ok", false}, {"stale", true}, {"error", "stale request"}});
                return;
            }
            c->latest_seq = seq;
            apply(*c, body);
            std::unique_ptr<session::Session> sized;
            try {
                sized = make_session(c->text, page_source(*c), c->sets, size);
            } catch (const InvalidInput& e) {
                throw BadRequest(400, e.what());
            }
            toml = "# Rendered by phasespace serve from " +
                   safe_name(options.scenes[c->scene].name) +
                   "; `phasespace render` of this file gives the same PNG\n" +
                   scene::to_toml(sized->scene());
            // what is rendered is what the file says, read back
            scene = scene::parse_scene(toml, page_source(*c));
        }
        const auto submitted = Clock::now();
        const double parse_ms =
            std::chrono::duration<double, std::milli>(submitted - received).count();
        RenderResult r = pool.submit(c->id, seq, std::move(scene)).get();
        const double total_ms =
            std::chrono::duration<double, std::milli>(Clock::now() - submitted).count();
        switch (r.status) {
            case RenderResult::Status::ok:
                break;
            case RenderResult::Status::stale:
                reply_json(res, 409, {{"ok", false}, {"stale", true}, {"error", "stale request"}});
                return;
            case RenderResult::Status::busy:
                reply_json(res, 503, {{"ok", false}, {"error", r.error}});
                return;
            case RenderResult::Status::invalid:
                reply_json(res, 400, {{"ok", false}, {"error", r.error}});
                return;
            case RenderResult::Status::failed:
                reply_json(res, 500, {{"ok", false}, {"error", r.error}});
                return;
        }
        {
            const std::lock_guard lock(c->mutex);
            if (seq > c->shown_seq) {
                c->shown_seq = seq;
                c->png = r.png;
                c->scene_toml = toml;
            }
        }
        res.status = 200;
        res.set_header("X-Phasespace-Seq", std::to_string(seq));
        // where the time went, for the page's status line and the latency measurement
        res.set_header("Server-Timing", "parse;dur=" + format_fixed(parse_ms) + ", queue;dur=" +
                                            format_fixed(total_ms - r.render_ms - r.encode_ms) +
                                            ", render;dur=" + format_fixed(r.render_ms) +
                                            ", encode;dur=" + format_fixed(r.encode_ms));
        res.set_content(reinterpret_cast<const char*>(r.png.data()), r.png.size(), "image/png");
    }

    void controls(const httplib::Request& req, httplib::Response& res) {
        const std::shared_ptr<Client> c = client_of(req);
        const std::lock_guard lock(c->mutex);
        json sets = json::object();
        for (const auto& [k, v] : c->sets) sets[k] = v;
        reply_json(res, 200,
                   {{"ok", true}, {"controls", controls_of(c->session->scene())}, {"sets", sets}});
    }

    void download(const httplib::Request& req, httplib::Response& res, bool png) {
        const std::shared_ptr<Client> c = client_of(req);
        const std::lock_guard lock(c->mutex);
        if (c->shown_seq == 0) throw BadRequest(404, "nothing rendered yet");
        const std::string name = safe_name(options.scenes[c->scene].name);
        if (png) {
            res.set_content(reinterpret_cast<const char*>(c->png.data()), c->png.size(),
                            "image/png");
        } else {
            res.set_content(c->scene_toml, "application/toml");
        }
        res.set_header("Content-Disposition",
                       "attachment; filename=\"" + name + (png ? ".png\"" : ".toml\""));
    }

    void save(const httplib::Request& req, httplib::Response& res) {
        if (options.allow_save.empty())
            throw BadRequest(403, "saving is off: start the server with --allow-save DIR");
        const json body = parse_body(req);
        const std::shared_ptr<Client> c = client_of(uint_field(body, "client"));
        const json& name = field(body, "name");
        if (!name.is_string() || !valid_save_name(name.get<std::string>()))
            throw BadRequest(400, "field \"name\": expected 1-64 characters of A-Z a-z 0-9 _ -");
        const std::lock_guard lock(c->mutex);
        if (c->shown_seq == 0) throw BadRequest(404, "nothing rendered yet");
        const std::filesystem::path base = options.allow_save / name.get<std::string>();
        std::filesystem::path png = base, toml = base;
        png += ".png";
        toml += ".toml";
        io::write_file_atomic(png, c->png);
        io::write_file_atomic(toml,
                              std::span(reinterpret_cast<const std::byte*>(c->scene_toml.data()),
                                        c->scene_toml.size()));
        reply_json(res, 200, {{"ok", true}, {"png", png.string()}, {"scene", toml.string()}});
    }

    void asset(httplib::Response& res, const char* file, const char* type) {
        const auto bytes = embedded::web(file);
        res.set_content(reinterpret_cast<const char*>(bytes.data()), bytes.size(), type);
    }

    /// Runs `handler`, turning what it throws into a JSON error: the server never ends
    /// because of a request.
    template <class F>
    httplib::Server::Handler guarded(F handler) {
        return [this, handler](const httplib::Request& req, httplib::Response& res) {
            try {
                handler(req, res);
            } catch (const BadRequest& e) {
                reply_json(res, e.status, json::parse(json_error(e.what(), e.line, e.column)));
            } catch (const InvalidInput& e) {
                reply_json(res, 400, json::parse(json_error(e.what())));
            } catch (const std::bad_alloc&) {
                reply_json(res, 500, json::parse(json_error("out of memory")));
            } catch (const std::exception& e) {
                reply_json(res, 500, json::parse(json_error(e.what())));
            }
        };
    }

    httplib::Server::HandlerResponse check(const httplib::Request& req, httplib::Response& res) {
        const std::string host = req.get_header_value("Host");
        if (!host_allowed(authority, host)) {
            reply_json(res, 403,
                       json::parse(json_error("the Host header does not name this server")));
            return httplib::Server::HandlerResponse::Handled;
        }
        if (!origin_allowed(authority, req.get_header_value("Origin"), host)) {
            reply_json(res, 403, json::parse(json_error("cross-origin request refused")));
            return httplib::Server::HandlerResponse::Handled;
        }
        const std::string query = req.get_param_value("token");
        const std::string header = req.get_header_value("X-Phasespace-Token");
        const std::string cookie =
            cookie_value(req.get_header_value("Cookie"), kTokenCookie).value_or("");
        if (token_matches(query, token)) {
            res.set_header("Set-Cookie", std::string(kTokenCookie) + "=" + token +
                                             "; Path=/; HttpOnly; SameSite=Strict");
        } else if (!token_matches(header, token) && !token_matches(cookie, token)) {
            reply_json(
                res, 403,
                json::parse(json_error(
                    "access token missing or wrong: open the URL phasespace serve printed")));
            return httplib::Server::HandlerResponse::Handled;
        }
        return httplib::Server::HandlerResponse::Unhandled;
    }

    void routes() {
        http.new_task_queue = [] { return new httplib::ThreadPool(12); };
        http.set_payload_max_length(kMaxBody);
        http.set_read_timeout(5, 0);
        http.set_write_timeout(5, 0);
        http.set_keep_alive_timeout(2);  // a page's idle connection delays a stop by at most this
        http.set_keep_alive_max_count(10000);
        http.set_default_headers({
            {"Cache-Control", "no-store"},
            {"X-Content-Type-Options", "nosniff"},
            {"Referrer-Policy", "no-referrer"},
            {"X-Frame-Options", "DENY"},
            {"Content-Security-Policy",
             "default-src 'self'; img-src 'self' blob:; frame-ancestors 'none'"},
        });
        http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
            return check(req, res);
        });
        http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
            if (!res.body.empty()) return;
            const std::string message = res.status == 413   ? "the request body is over 1 MiB"
                                        : res.status == 404 ? "no such page"
                                                            : "HTTP " + std::to_string(res.status);
            res.set_content(json_error(message), "application/json");
        });
        http.set_exception_handler(
            [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
                reply_json(res, 500, json::parse(json_error("internal error")));
            });
        http.Get("/favicon.ico", [](const auto&, auto& res) { res.status = 204; });
        http.Get("/", guarded([this](const auto&, auto& res) {
                     asset(res, "index.html", "text/html; charset=utf-8");
                 }));
        http.Get("/app.js", guarded([this](const auto&, auto& res) {
                     asset(res, "app.js", "text/javascript; charset=utf-8");
                 }));
        http.Get("/app.css", guarded([this](const auto&, auto& res) {
                     asset(res, "app.css", "text/css; charset=utf-8");
                 }));
        http.Get(
            "/api/scenes", guarded([this](const auto&, auto& res) {
                json names = json::array(), schemes = json::array(), themes = json::array();
                for (const SceneSource& s : options.scenes) names.push_back(s.name);
                for (const sim::SchemePtr& s : sim::builtin_schemes())
                    schemes.push_back(s->info().name);
                for (const char* t : {"light", "dark", "transparent-light", "transparent-dark"})
                    themes.push_back(t);
                reply_json(res, 200,
                           {{"ok", true},
                            {"scenes", names},
                            {"schemes", schemes},
                            {"themes", themes},
                            {"save", !options.allow_save.empty()}});
            }));
        http.Post("/api/clients",
                  guarded([this](const auto& req, auto& res) { new_client(req, res); }));
        http.Post("/api/render", guarded([this](const auto& req, auto& res) { render(req, res); }));
        http.Get("/api/controls",
                 guarded([this](const auto& req, auto& res) { controls(req, res); }));
        http.Get("/api/png",
                 guarded([this](const auto& req, auto& res) { download(req, res, true); }));
        http.Get("/api/scene",
                 guarded([this](const auto& req, auto& res) { download(req, res, false); }));
        http.Post("/api/save", guarded([this](const auto& req, auto& res) { save(req, res); }));
    }

    void start() {
        int port = options.port;
        bool bound = false;
        if (port == 0) {
            port = http.bind_to_any_port(options.host);
            bound = port > 0;
        } else {
            bound = http.bind_to_port(options.host, port);
        }
        if (!bound)
            throw Error("serve: cannot listen on " + options.host + ":" +
                        std::to_string(options.port) +
                        " (in use, or not an address of this machine)");
        authority = authority_for(options.host, port);
        options.port = port;
        listener = std::thread([this] { http.listen_after_bind(); });
    }

    void stop() {
        std::call_once(stopped, [this] {
            http.stop();
            if (listener.joinable()) listener.join();
        });
    }
};

Server::Server(ServeOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
    impl_->start();
}

Server::~Server() { stop(); }

int Server::port() const { return impl_->options.port; }

const std::string& Server::token() const { return impl_->token; }

std::string Server::url() const {
    std::string host = impl_->options.host;
    if (host == "0.0.0.0" || host == "::") host = "127.0.0.1";
    if (host.find(':') != std::string::npos && !host.starts_with("[")) host = "[" + host + "]";
    return "http://" + host + ":" + std::to_string(port()) + "/?token=" + impl_->token;
}

void Server::stop() { impl_->stop(); }

}  // namespace phasespace::server
