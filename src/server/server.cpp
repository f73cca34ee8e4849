#include "server/server.h"

#include <httplib.h>

#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "animation/animate.h"
#include "animation/frame_plan.h"
#include "animation/frame_renderer.h"
#include "animation/streamed_frames.h"
#include "animation/video.h"
#include "core/error.h"
#include "core/format.h"
#include "embedded/web.h"
#include "figure/density_stream.h"
#include "figure/runs.h"
#include "golden/report.h"
#include "io/atomic_file.h"
#include "io/png.h"
#include "io/temp_dir.h"
#include "plot/theme.h"
#include "scene/cost.h"
#include "scene/names.h"
#include "server/listen.h"
#include "server/render_pool.h"
#include "server/requests.h"
#include "session/session.h"
#include "session/session_commands.h"
#include "sim/force.h"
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

/// One play stream (Server-Sent Events): a producer thread renders the animation's frames on the
/// pool, paced to the animation's fps (a frame whose time has passed is skipped), into a
/// bounded queue that the HTTP thread writes out; a reader that stops reading makes the queue
/// drop its oldest frames, never the producer or the pool wait for it.
struct Stream {
    struct Frame {
        std::int64_t k = 0;
        double t = 0;
        std::vector<std::byte> png;
    };
    explicit Stream(std::size_t capacity) : queue(capacity) {}
    ~Stream() { end(); }
    /// Ends the stream (the page left, a newer play, the server stopping) and joins the producer.
    void end() {
        stop_flag = SIGTERM;
        queue.close();
        {
            const std::lock_guard lock(mutex);
            ended = true;
        }
        wake.notify_all();
        const std::lock_guard lock(join_mutex);
        if (producer.joinable()) producer.join();
    }
    /// Waits until `when` or the end; true when ended.
    bool wait_until(std::chrono::steady_clock::time_point when) {
        std::unique_lock lock(mutex);
        return wake.wait_until(lock, when, [&] { return ended; });
    }
    DroppingQueue<Frame> queue;
    std::mutex mutex;
    std::condition_variable wake;
    bool ended = false;
    std::int64_t frames = 0;                ///< the animation's frame count
    std::atomic<std::int64_t> skipped = 0;  ///< frames skipped to keep the animation's time
    std::atomic<std::int64_t> sent = 0;     ///< frames written to the page
    std::string error;  ///< the producer's failure, sent as the last event (mutex)
    /// SIGTERM once the stream ends: a streamed frame's stepping stops between tiles of springs
    volatile std::sig_atomic_t stop_flag = 0;
    std::mutex join_mutex;
    std::thread producer;  ///< set before the stream is published
};

/// The bytes of the file `path` (one the server just wrote).
std::vector<std::byte> read_bytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) throw Error("serve: cannot read " + path.string());
    const auto* b = reinterpret_cast<const std::byte*>(text.data());
    return {b, b + text.size()};
}

/// Frames a play stream holds for a slow reader; more drop the oldest.
constexpr std::size_t kStreamQueue = 2;
/// Play streams at once (each a producer thread and an HTTP thread).
constexpr std::size_t kMaxStreams = 4;
/// Pool lanes (RenderPool's client key) of a client's play frames and downloads, apart from
/// its previews so that neither replaces the other.
constexpr std::uint64_t kStreamLane = std::uint64_t{1} << 62;
constexpr std::uint64_t kDownloadLane = std::uint64_t{1} << 63;

/// The scrubber's frames of a page's scene whose runs stream (figure::density_streams), kept
/// between /api/frame requests: a later frame steps on from the last one asked, an earlier one
/// from the start, instead of recording the whole run for each.
struct Scrub {
    explicit Scrub(scene::Scene s, core::StopToken stop)
        : scene(std::move(s)),
          frames(scene, {.first_spring = 0,
                         .end_spring = static_cast<std::size_t>(-1),
                         .stop = stop,
                         .undone = "the frame was not rendered"}) {}
    std::mutex mutex;  ///< one frame at a time
    const scene::Scene scene;
    animation::StreamedFrames frames;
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
    std::string scene_toml;          ///< the scene file that renders png
    std::shared_ptr<Stream> stream;  ///< the play stream, if one runs
    std::shared_ptr<Scrub> scrub;    ///< the scrubber's streamed frames, if it has asked any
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
        {"force", s.model.force},
    };
    json params = json::array();
    const sim::ForcePtr law = s.model.force_law();  // none: linear
    for (const sim::ForceParam& p : law ? law->params() : std::vector<sim::ForceParam>{}) {
        params.push_back({{"name", p.name},
                          {"value", s.model.param_values(p).front()},
                          {"default", p.default_value}});
    }
    j["params"] = params;
    const animation::FramePlan plan = animation::plan_frames(animation::animation_scene(s));
    j["animation"] = {{"frames", plan.frames},
                      {"fps", plan.fps},
                      {"time_scale", plan.time_scale},
                      {"run_end", plan.run_end}};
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
    /// SIGTERM once the server stops: streamed frames stop stepping between tiles of springs
    volatile std::sig_atomic_t stop_flag = 0;
    RenderPool pool;
    std::mutex clients_mutex;
    std::map<std::uint64_t, std::shared_ptr<Client>> clients;
    std::uint64_t next_client = 1;
    std::atomic<std::uint64_t> next_download = 1;
    std::mutex streams_mutex;
    std::vector<std::weak_ptr<Stream>> streams;  ///< to end at stop()
    bool stopping = false;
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
                // another law or a new params table: the old law's parameters go with it
                if (key == "model.force" || key == "model.params")
                    std::erase_if(
                        sets, [](const auto& p) { return p.first.starts_with("model.params."); });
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
        if (!reply_failed(res, r)) return;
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

    /// The scene of `c`'s figure on screen (the downloaded scene file, read back), as
    /// `phasespace render` / `animate` read that file. Throws 404 before the first render.
    scene::Scene shown_scene(Client& c) {
        const std::lock_guard lock(c.mutex);
        c.used = Clock::now();
        if (c.shown_seq == 0) throw BadRequest(404, "nothing rendered yet");
        return scene::parse_scene(c.scene_toml, page_source(c));
    }

    /// The query parameter `name` as an integer in [lo, hi].
    static std::int64_t int_param(const httplib::Request& req, const char* name, std::int64_t lo,
                                  std::int64_t hi) {
        const std::string v = req.get_param_value(name);
        std::int64_t x = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
        if (v.empty() || ec != std::errc() || end != v.data() + v.size() || x < lo || x > hi)
            throw BadRequest(400, std::string("query \"") + name + "\": expected an integer " +
                                      std::to_string(lo) + " ... " + std::to_string(hi));
        return x;
    }

    /// The PNG of animation frame `k` of `s` (an animation scene with energy limits): the bytes
    /// `phasespace animate --format frames` writes for it.
    static void render_frame(figure::SceneRenderer& renderer, const scene::Scene& s,
                             const animation::FramePlan& plan, std::int64_t k,
                             sim::WindowedRecording& runs, RenderResult& r) {
        const auto t0 = Clock::now();
        animation::FrameRenderer frames(renderer, s);
        io::Image image;
        frames.render(runs.until(plan.time(k)), &image);
        const auto t1 = Clock::now();
        r.png = io::encode_png(image, animation::kFramePng);
        r.render_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
        r.encode_ms = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
    }

    /// As render_frame, of a scene whose runs stream: `frames` steps to frame k's time.
    static void render_streamed_frame(figure::SceneRenderer& renderer,
                                      animation::StreamedFrames& frames, std::int64_t k,
                                      RenderResult& r) {
        const auto t0 = Clock::now();
        io::Image image;
        frames.render(renderer, k, image);
        const auto t1 = Clock::now();
        r.png = io::encode_png(image, animation::kFramePng);
        r.render_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
        r.encode_ms = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
    }

    /// GET /api/frame?client=N&seq=S&frame=K: the scrubber's frame K of the figure on screen
    /// (the state at t = K time_scale / fps), as `animate --format frames` draws it.
    void frame(const httplib::Request& req, httplib::Response& res) {
        const std::shared_ptr<Client> c = client_of(req);
        const auto seq = static_cast<std::uint64_t>(int_param(req, "seq", 1, INT64_MAX));
        const scene::Scene s =
            animation::with_energy_limits(animation::animation_scene(shown_scene(*c)));
        const animation::FramePlan plan = animation::plan_frames(s);
        const std::int64_t k = int_param(req, "frame", 0, plan.frames - 1);
        {
            const std::lock_guard lock(c->mutex);
            if (seq <= c->latest_seq) {
                reply_json(res, 409, {{"ok", false}, {"stale", true}, {"error", "stale request"}});
                return;
            }
            c->latest_seq = seq;
        }
        std::shared_ptr<Scrub> scrub;
        if (figure::density_streams(s)) {
            const std::lock_guard lock(c->mutex);
            if (!c->scrub || c->scrub->scene != s)
                c->scrub = std::make_shared<Scrub>(s, core::StopToken(&stop_flag));
            scrub = c->scrub;
        }
        RenderResult r =
            pool.submit_task(
                    c->id, seq,
                    [&s, &plan, k, &scrub](figure::SceneRenderer& renderer, RenderResult& out) {
                        if (scrub) {
                            const std::lock_guard lock(scrub->mutex);
                            render_streamed_frame(renderer, scrub->frames, k, out);
                            return;
                        }
                        sim::WindowedRecording runs = animation::record_scene(s);
                        render_frame(renderer, s, plan, k, runs, out);
                    })
                .get();
        if (!reply_failed(res, r)) return;
        res.set_header("X-Phasespace-Frame", std::to_string(k));
        res.set_header("X-Phasespace-Time", format_number(plan.time(k)));
        res.set_content(reinterpret_cast<const char*>(r.png.data()), r.png.size(), "image/png");
    }

    /// Answers a result that is not ok; true when it is ok (nothing answered).
    static bool reply_failed(httplib::Response& res, const RenderResult& r) {
        switch (r.status) {
            case RenderResult::Status::ok:
                return true;
            case RenderResult::Status::stale:
                reply_json(res, 409, {{"ok", false}, {"stale", true}, {"error", "stale request"}});
                break;
            case RenderResult::Status::busy:
                reply_json(res, 503, {{"ok", false}, {"error", r.error}});
                break;
            case RenderResult::Status::invalid:
                reply_json(res, 400, {{"ok", false}, {"error", r.error}});
                break;
            case RenderResult::Status::failed:
                reply_json(res, 500, {{"ok", false}, {"error", r.error}});
                break;
        }
        return false;
    }

    /// One Server-Sent Event: `event` with the one-line JSON `data`.
    static std::string sse(const char* event, const json& data) {
        std::string out = "event: ";
        out += event;
        out += "\ndata: ";
        out += dump(data);
        out += "\n\n";
        return out;
    }

    /// GET /api/play?client=N&from=K: the animation of the figure on screen from frame K, pushed
    /// as Server-Sent Events ("frame": {frame, frames, t, dropped, skipped, png (base64)}, then
    /// "end"). A newer play of the client, the page going away or the server stopping ends it.
    void play(const httplib::Request& req, httplib::Response& res) {
        const std::shared_ptr<Client> c = client_of(req);
        auto s = std::make_shared<const scene::Scene>(
            animation::with_energy_limits(animation::animation_scene(shown_scene(*c))));
        // the budgets of these frames, as `animate --format frames` checks them
        scene::check_cost(*s, scene::Request::frames);
        const animation::FramePlan plan = animation::plan_frames(*s);
        const std::int64_t from =
            req.has_param("from") ? int_param(req, "from", 0, plan.frames - 1) : 0;
        auto stream = std::make_shared<Stream>(kStreamQueue);
        stream->frames = plan.frames;
        {
            const std::lock_guard lock(streams_mutex);
            if (stopping) throw BadRequest(503, "the server is stopping");
            std::erase_if(streams, [](const std::weak_ptr<Stream>& w) { return w.expired(); });
            if (streams.size() >= kMaxStreams)
                throw BadRequest(
                    503, "too many play streams (at most " + std::to_string(kMaxStreams) + ")");
            streams.push_back(stream);  // its producer is not started: end() joins nothing yet
        }
        const std::uint64_t lane = c->id | kStreamLane;
        Stream* raw = stream.get();
        const auto produce = [this, raw, s, plan, from, lane] {
            // a scene whose runs stream steps from frame to frame (stopped between tiles of
            // springs when the stream ends), else it is recorded once
            std::optional<animation::StreamedFrames> streamed;
            std::optional<sim::WindowedRecording> runs;
            if (figure::density_streams(*s))
                streamed.emplace(*s,
                                 figure::StreamOptions{.first_spring = 0,
                                                       .end_spring = static_cast<std::size_t>(-1),
                                                       .stop = core::StopToken(&raw->stop_flag),
                                                       .undone = "the play stream ended"});
            else
                runs.emplace(animation::record_scene(*s));
            const auto start = Clock::now();
            std::uint64_t seq = 0;
            for (std::int64_t k = from; k < plan.frames;) {
                RenderResult r =
                    pool.submit_task(lane, ++seq,
                                     [&](figure::SceneRenderer& renderer, RenderResult& out) {
                                         if (streamed)
                                             render_streamed_frame(renderer, *streamed, k, out);
                                         else
                                             render_frame(renderer, *s, plan, k, *runs, out);
                                     })
                        .get();
                if (r.status == RenderResult::Status::busy) {
                    // the pool is full: try this frame again at the next frame's time
                    if (raw->wait_until(Clock::now() +
                                        std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(1 / plan.fps))))
                        return;
                    continue;
                }
                if (r.status != RenderResult::Status::ok) {
                    const std::lock_guard lock(raw->mutex);
                    raw->error = r.error.empty() ? "the frame was not rendered" : r.error;
                    break;
                }
                if (!raw->queue.push({k, plan.time(k), std::move(r.png)})) return;
                // frame j is due at start + (j - from) / fps: wait for the next, or skip to the
                // one due now when rendering is slower than the animation
                const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
                const auto due = static_cast<std::int64_t>(std::floor(elapsed * plan.fps)) + from;
                const std::int64_t next = std::max(k + 1, std::min(due, plan.frames - 1));
                if (next > k + 1) raw->skipped += next - (k + 1);
                k = next;
                if (k >= plan.frames) break;
                const auto when =
                    start +
                    std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>(static_cast<double>(k - from) / plan.fps));
                if (raw->wait_until(when)) return;
            }
        };
        {
            const std::lock_guard lock(stream->join_mutex);  // end() may run on another thread
            stream->producer = std::thread([raw, produce] {
                try {
                    produce();
                } catch (const std::exception& e) {  // the simulation's (out of memory, ...)
                    const std::lock_guard error_lock(raw->mutex);
                    raw->error = e.what();
                }
                raw->queue.close();
            });
        }
        std::shared_ptr<Stream> previous;
        {
            const std::lock_guard lock(c->mutex);
            previous = std::exchange(c->stream, stream);
        }
        if (previous) previous->end();
        res.set_header("X-Accel-Buffering", "no");
        res.set_chunked_content_provider(
            "text/event-stream",
            [stream](std::size_t, httplib::DataSink& sink) {
                std::optional<Stream::Frame> f = stream->queue.pop();
                std::string event;
                if (f) {
                    event = sse("frame", {{"frame", f->k},
                                          {"frames", stream->frames},
                                          {"t", f->t},
                                          {"dropped", stream->queue.dropped()},
                                          {"skipped", stream->skipped.load()},
                                          {"png", golden::base64(f->png)}});
                } else {
                    std::lock_guard lock(stream->mutex);
                    event = stream->ended ? sse("end", {{"stopped", true}})
                            : stream->error.empty()
                                ? sse("end", {{"frames", stream->frames},
                                              {"dropped", stream->queue.dropped()}})
                                : sse("failure", {{"error", stream->error}});
                }
                if (!sink.is_writable() || !sink.write(event.data(), event.size())) {
                    stream->end();
                    return false;
                }
                if (f) ++stream->sent;
                if (!f) sink.done();
                return true;
            },
            [stream](bool) { stream->end(); });
    }

    /// GET /api/animation?client=N&format=gif|mp4: the animation of the figure on screen, the
    /// bytes `phasespace animate` writes for the downloaded scene (through a private temporary
    /// folder that is removed at once; the scene's budgets hold).
    void animation_download(const httplib::Request& req, httplib::Response& res) {
        const std::shared_ptr<Client> c = client_of(req);
        const std::string format = req.get_param_value("format");
        if (format != "gif" && format != "mp4")
            throw BadRequest(400, "query \"format\": expected gif or mp4");
        if (format == "mp4" && !ffmpeg_found())
            throw BadRequest(501,
                             "MP4 needs ffmpeg (Debian package ffmpeg), which is not installed");
        const scene::Scene s = shown_scene(*c);
        RenderResult r =
            pool.submit_task(
                    c->id | kDownloadLane, next_download++,
                    [&](figure::SceneRenderer& renderer, RenderResult& out) {
                        const io::TempDir folder("phasespace-serve");
                        const std::filesystem::path file = folder.path() / ("animation." + format);
                        const auto t0 = Clock::now();
                        animation::AnimateParams params;
                        params.output = file;
                        params.format = format == "gif" ? animation::AnimationFormat::gif
                                                        : animation::AnimationFormat::mp4;
                        animation::animate_scene(renderer, animation::animation_scene(s), params);
                        out.png = read_bytes(file);
                        out.render_ms =
                            std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
                    })
                .get();
        if (!reply_failed(res, r)) return;
        attach(res, *c, r.png, format == "gif" ? "image/gif" : "video/mp4", "." + format);
    }

    /// GET /api/vector?client=N&format=pdf|svg: the figure on screen as `phasespace render -o
    /// FILE.pdf` (.svg) of the downloaded scene writes it.
    void vector_download(const httplib::Request& req, httplib::Response& res) {
        const std::shared_ptr<Client> c = client_of(req);
        const std::string format = req.get_param_value("format");
        if (format != "pdf" && format != "svg")
            throw BadRequest(400, "query \"format\": expected pdf or svg");
        const scene::Scene s = shown_scene(*c);
        const scene::Format f = format == "pdf" ? scene::Format::pdf : scene::Format::svg;
        RenderResult r =
            pool.submit_task(c->id | kDownloadLane, next_download++,
                             [&](figure::SceneRenderer& renderer, RenderResult& out) {
                                 render::VectorDocument document(figure::vector_params(f));
                                 renderer.render_page(s, document);  // streamed, or recorded
                                 const std::string bytes = document.finish();
                                 const auto* b = reinterpret_cast<const std::byte*>(bytes.data());
                                 out.png.assign(b, b + bytes.size());
                             })
                .get();
        if (!reply_failed(res, r)) return;
        attach(res, *c, r.png, format == "pdf" ? "application/pdf" : "image/svg+xml", "." + format);
    }

    /// `bytes` as the reply, a download named after the client's scene with `extension`.
    void attach(httplib::Response& res, const Client& c, const std::vector<std::byte>& bytes,
                const char* type, const std::string& extension) {
        res.set_content(reinterpret_cast<const char*>(bytes.data()), bytes.size(), type);
        std::string disposition = "attachment; filename=\"";
        disposition += safe_name(options.scenes[c.scene].name);
        disposition += extension;
        disposition += "\"";
        res.set_header("Content-Disposition", disposition);
    }

    bool ffmpeg_found() const {
        try {
            (void)animation::check_ffmpeg();
            return true;
        } catch (const Error&) {
            return false;
        }
    }

    void controls(const httplib::Request& req, httplib::Response& res) {
        const std::shared_ptr<Client> c = client_of(req);
        const std::lock_guard lock(c->mutex);
        json sets = json::object();
        for (const auto& [k, v] : c->sets) sets[k] = v;
        json play = nullptr;
        if (c->stream) {
            play = {{"playing", !c->stream->queue.closed()},
                    {"sent", c->stream->sent.load()},
                    {"dropped", c->stream->queue.dropped()},
                    {"skipped", c->stream->skipped.load()}};
        }
        reply_json(res, 200,
                   {{"ok", true},
                    {"controls", controls_of(c->session->scene())},
                    {"sets", sets},
                    {"play", play}});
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
        if (const std::string why = refused_access(req, res, authority, token, "phasespace serve");
            !why.empty()) {
            reply_json(res, 403, json::parse(json_error(why)));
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
        http.Get("/api/scenes", guarded([this](const auto&, auto& res) {
                     json names = json::array(), schemes = json::array(), themes = json::array();
                     for (const SceneSource& s : options.scenes) names.push_back(s.name);
                     for (const sim::SchemePtr& s : sim::builtin_schemes())
                         schemes.push_back(s->info().name);
                     for (const std::string_view t : plot::kThemes) themes.push_back(t);
                     json forces = json::array();
                     for (const std::string_view f : sim::force_presets()) forces.push_back(f);
                     reply_json(res, 200,
                                {{"ok", true},
                                 {"scenes", names},
                                 {"schemes", schemes},
                                 {"themes", themes},
                                 {"forces", forces},
                                 {"ffmpeg", ffmpeg_found()},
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
        http.Get("/api/frame", guarded([this](const auto& req, auto& res) { frame(req, res); }));
        http.Get("/api/play", guarded([this](const auto& req, auto& res) { play(req, res); }));
        http.Get("/api/animation",
                 guarded([this](const auto& req, auto& res) { animation_download(req, res); }));
        http.Get("/api/vector",
                 guarded([this](const auto& req, auto& res) { vector_download(req, res); }));
        http.Post("/api/save", guarded([this](const auto& req, auto& res) { save(req, res); }));
    }

    void start() {
        const int port = bind_listener(http, options.host, options.port, "serve");
        authority = authority_for(options.host, port);
        options.port = port;
        listener = std::thread([this] { http.listen_after_bind(); });
    }

    void stop() {
        std::call_once(stopped, [this] {
            std::vector<std::shared_ptr<Stream>> open;
            {
                const std::lock_guard lock(streams_mutex);
                stopping = true;
                stop_flag = SIGTERM;
                for (const std::weak_ptr<Stream>& w : streams)
                    if (auto st = w.lock()) open.push_back(std::move(st));
            }
            for (const auto& st : open) st->end();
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
