#include "server/review.h"

#include <httplib.h>

#include <atomic>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/bounded_read.h"
#include "core/error.h"
#include "golden/approve.h"
#include "golden/report.h"
#include "server/listen.h"
#include "server/requests.h"

namespace phasespace::server {

using json = nlohmann::json;

namespace {

void reply_json(httplib::Response& res, int status, const json& j) {
    res.status = status;
    res.set_content(j.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}

void reply_error(httplib::Response& res, int status, const std::string& message) {
    res.status = status;
    res.set_content(json_error(message), "application/json");
}

}  // namespace

struct ReviewServer::Impl {
    ReviewOptions options;
    std::string token;
    Authority authority;
    httplib::Server http;
    std::thread listener;
    std::once_flag stopped;
    std::mutex approving;  ///< one approval at a time: they share hashes and fingerprint files
    std::atomic<int> approved{0};

    explicit Impl(ReviewOptions o)
        : options(std::move(o)), token(options.token.empty() ? make_token() : options.token) {
        routes();
    }

    httplib::Server::HandlerResponse check(const httplib::Request& req, httplib::Response& res) {
        if (const std::string why = refused_access(req, res, authority, token, "golden review");
            !why.empty()) {
            reply_error(res, 403, why);
            return httplib::Server::HandlerResponse::Handled;
        }
        return httplib::Server::HandlerResponse::Unhandled;
    }

    /// report.html with the page's settings (the token for its approve requests) at the marker.
    void page(httplib::Response& res) {
        const std::filesystem::path file = options.report_dir / "report.html";
        BoundedRead how;
        how.what = "golden report";
        how.cap = std::size_t{1} << 30;  // the images are inlined
        std::string html = read_bounded(file, how);
        const std::string settings =
            "<script>window.PHASESPACE_REVIEW=" + json{{"token", token}}.dump() + ";</script>";
        const std::size_t at = html.find(golden::kReviewMarker);
        if (at == std::string::npos) {
            throw Error(file.string() + ": not a golden report.html (no review tool in it)");
        }
        html.replace(at, golden::kReviewMarker.size(), settings);
        res.status = 200;
        res.set_content(html, "text/html; charset=utf-8");
    }

    void approve(const httplib::Request& req, httplib::Response& res) {
        json body;
        try {
            body = json::parse(req.body);
        } catch (const json::exception&) {
            return reply_error(res, 400, "the request body is not JSON");
        }
        if (!body.is_object() || !body.contains("case") || !body["case"].is_string()) {
            return reply_error(res, 400, "missing field \"case\" (a case name)");
        }
        golden::ApproveParams p;
        p.report_dir = options.report_dir;
        p.cases = {body["case"].get<std::string>()};
        const std::lock_guard lock(approving);
        const std::vector<golden::Approved> done = golden::approve_baselines(options.manifest, p);
        json written = json::array();
        for (const golden::Approved& a : done) {
            for (const std::filesystem::path& f : a.written) written.push_back(f.string());
        }
        approved += int(done.size());
        reply_json(res, 200, {{"ok", true}, {"case", p.cases.front()}, {"written", written}});
    }

    template <class F>
    httplib::Server::Handler guarded(F handler) {
        return [handler](const httplib::Request& req, httplib::Response& res) {
            try {
                handler(req, res);
            } catch (const InvalidInput& e) {
                reply_error(res, 400, e.what());
            } catch (const std::exception& e) {
                reply_error(res, 500, e.what());
            }
        };
    }

    void routes() {
        http.new_task_queue = [] { return new httplib::ThreadPool(4); };
        http.set_payload_max_length(kMaxBody);
        http.set_read_timeout(5, 0);
        http.set_write_timeout(5, 0);
        http.set_keep_alive_timeout(2);
        http.set_default_headers({
            {"Cache-Control", "no-store"},
            {"X-Content-Type-Options", "nosniff"},
            {"Referrer-Policy", "no-referrer"},
            {"X-Frame-Options", "DENY"},
            // the report is one file: inline style and script, data: images, requests to itself
            {"Content-Security-Policy",
             "default-src 'none'; img-src data:; style-src 'unsafe-inline'; script-src "
             "'unsafe-inline'; connect-src 'self'; frame-ancestors 'none'"},
        });
        http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
            return check(req, res);
        });
        http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
            if (!res.body.empty()) return;
            reply_error(res, res.status,
                        res.status == 413   ? "the request body is over 1 MiB"
                        : res.status == 404 ? "no such page"
                                            : "HTTP " + std::to_string(res.status));
        });
        http.set_exception_handler(
            [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
                reply_error(res, 500, "internal error");
            });
        http.Get("/favicon.ico", [](const auto&, auto& res) { res.status = 204; });
        http.Get("/", guarded([this](const auto&, auto& res) { page(res); }));
        http.Post("/api/approve",
                  guarded([this](const auto& req, auto& res) { approve(req, res); }));
    }

    void start() {
        const int port = bind_listener(http, options.host, options.port, "golden review");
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

ReviewServer::ReviewServer(ReviewOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {
    impl_->start();
}

ReviewServer::~ReviewServer() { stop(); }

int ReviewServer::port() const { return impl_->options.port; }

const std::string& ReviewServer::token() const { return impl_->token; }

std::string ReviewServer::url() const {
    return "http://" + impl_->options.host + ":" + std::to_string(port()) +
           "/?token=" + impl_->token;
}

int ReviewServer::approved() const { return impl_->approved; }

void ReviewServer::stop() { impl_->stop(); }

}  // namespace phasespace::server
