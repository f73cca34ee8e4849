#pragma once
// `phasespace golden review`: a golden report served on loopback with approve buttons
// (assets/docs/golden.md#review). The same request checks as `phasespace serve` (Host, Origin,
// the access token in the query, a header or the cookie; server/requests.h); POST
// /api/approve {"case": NAME} writes that case's kept actual image as its baseline
// (golden::approve_baselines).

#include <filesystem>
#include <memory>
#include <string>

#include "golden/manifest.h"

namespace phasespace::server {

struct ReviewOptions {
    std::string host = "127.0.0.1";    ///< loopback only (app refuses others)
    int port = 0;                      ///< 0: any free port
    std::string token;                 ///< empty: a fresh random one
    golden::Manifest manifest;         ///< the cases approvals write baselines for
    std::filesystem::path report_dir;  ///< holds report.html, report.json, NAME.actual.png
};

class ReviewServer {
  public:
    /// Binds (throws Error naming host:port when it cannot) and serves on background threads.
    explicit ReviewServer(ReviewOptions options);
    /// Stops serving and joins every thread.
    ~ReviewServer();
    ReviewServer(const ReviewServer&) = delete;
    ReviewServer& operator=(const ReviewServer&) = delete;

    int port() const;
    const std::string& token() const;
    /// "http://127.0.0.1:PORT/?token=TOKEN".
    std::string url() const;
    /// The number of cases approved so far.
    int approved() const;
    /// Stops accepting requests (idempotent).
    void stop();

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace phasespace::server
