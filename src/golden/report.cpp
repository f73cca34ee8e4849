// The HTML and JUnit XML reports of a golden run.
#include "golden/report.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>

#include "core/format.h"
#include "embedded/review_web.h"
#include "golden/baselines.h"

namespace phasespace::golden {
namespace {

std::string number(double x, int precision = 6) {
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    if (std::isnan(x)) return "nan";
    std::ostringstream s;
    s.precision(precision);
    s << x;
    return s.str();
}

/// A similarity a passing case without a min_ssim bound leaves out (Metrics::ssim).
constexpr const char* kNotComputed = "not computed (passed; no min_ssim bound)";

std::string optional_text(const std::optional<long long>& v) {
    return v ? std::to_string(*v) : std::string("-");
}
std::string optional_text(const std::optional<double>& v) { return v ? number(*v) : "-"; }

std::string data_uri(const std::vector<std::byte>& png) {
    return "data:image/png;base64," + base64(png);
}

/// One image of a case; `role` (expected, actual, diff) names it for the review tool.
std::string figure(const char* label, const char* role, const std::vector<std::byte>& png,
                   const std::string& alt) {
    std::string out = "<figure><figcaption>" + std::string(label) + "</figcaption>";
    if (png.empty()) {
        out += "<div class=\"none\">" + xml_escape(alt) + "</div>";
    } else {
        out += "<img alt=\"" + xml_escape(label) + "\" data-role=\"" + role + "\" src=\"" +
               data_uri(png) + "\">";
    }
    return out + "</figure>\n";
}

}  // namespace

const char* const kReportCss = R"(
body{font:14px/1.45 system-ui,-apple-system,"Segoe UI",sans-serif;margin:24px;color:#1d2330;background:#f6f7f9}
h1{font-size:20px;margin:0 0 4px}h2{font-size:16px;margin:0 0 8px}
table{border-collapse:collapse;margin:8px 0}td,th{padding:3px 10px;border-bottom:1px solid #dde1e7;text-align:left;vertical-align:top}
th{background:#eceff3}td.n{text-align:right;font-variant-numeric:tabular-nums}
.passed{color:#1a7f37}.failed{color:#cf222e;font-weight:600}.written,.updated{color:#9a6700;font-weight:600}
section{background:#fff;border:1px solid #dde1e7;border-left:5px solid #cf222e;border-radius:4px;padding:12px 16px;margin:16px 0}
section.written,section.updated{border-left-color:#d4a72c}
.images{display:flex;gap:12px;flex-wrap:wrap}figure{margin:0;flex:1 1 30%;min-width:240px}
figcaption{font-weight:600;margin-bottom:4px}img{max-width:100%;border:1px solid #ccd;background:repeating-conic-gradient(#ddd 0 25%,#fff 0 50%) 0 0/16px 16px}
.none{padding:24px;border:1px dashed #ccd;color:#667}
.strip{display:flex;flex-wrap:wrap;gap:2px;align-items:center;margin:8px 0}.strip span{margin-right:6px}
.strip .frame{font:11px ui-monospace,monospace;min-width:26px;padding:1px 3px;border:1px solid #b7dfc1;border-radius:2px;background:#dafbe1;color:#1a7f37}
.strip .frame.failed{background:#ffebe9;border-color:#cf222e;color:#cf222e;font-weight:600}
.strip .frame.key{outline:2px solid #0969da;outline-offset:-1px}.strip .frame.shown{cursor:pointer}
.strip .frame.rv-frame-current{background:#0969da;color:#fff}
.env{color:#9a6700;font-weight:600}code,pre{font:12px ui-monospace,monospace}pre{white-space:pre-wrap;margin:4px 0}
)";

namespace {

const char* status_class(Status s) { return kStatusNames.name_of(s).data(); }

std::string metrics_table(const CaseResult& r) {
    const Tolerance& t = r.c->tolerance;
    std::ostringstream h;
    h << "<table><tr><th>metric</th><th>value</th><th>tolerance</th></tr>\n";
    if (r.metrics) {
        const Metrics& m = *r.metrics;
        h << "<tr><td>size</td><td class=\"n\">" << m.width << "x" << m.height
          << "</td><td>baseline " << m.baseline_width << "x" << m.baseline_height << "</td></tr>\n"
          << "<tr><td>differing pixels</td><td class=\"n\">" << m.diff_pixels << " of "
          << m.compared_pixels << "</td><td>max " << std::to_string(t.max_diff_pixels.value_or(0))
          << (t.max_diff_pixels ? "" : " (default)") << "</td></tr>\n"
          << "<tr><td>differing ratio</td><td class=\"n\">" << number(m.diff_ratio)
          << "</td><td>max " << optional_text(t.max_diff_ratio) << "</td></tr>\n"
          << "<tr><td>anti-aliased pixels</td><td class=\"n\">" << m.aa_pixels << "</td><td>max "
          << optional_text(t.max_aa_pixels) << (t.include_aa ? ", counted as differing" : "")
          << "</td></tr>\n"
          << "<tr><td>ignored pixels</td><td class=\"n\">" << m.ignored_pixels << "</td><td>"
          << t.ignore.size() << " rectangle(s)"
          << (t.mask.empty() ? "" : ", mask " + xml_escape(t.mask.filename().string()))
          << "</td></tr>\n"
          << "<tr><td>RMS</td><td class=\"n\">" << number(m.rms) << "</td><td></td></tr>\n"
          << "<tr><td>PSNR</td><td class=\"n\">" << number(m.psnr) << " dB</td><td></td></tr>\n"
          << "<tr><td>SSIM (Gaussian)</td><td class=\"n\">"
          << (m.ssim ? number(*m.ssim) : kNotComputed) << "</td><td>"
          << (t.min_ssim ? "min " + number(*t.min_ssim) : "") << "</td></tr>\n"
          << "<tr><td>box SSIM</td><td class=\"n\">"
          << (m.box_ssim ? number(*m.box_ssim) : kNotComputed) << "</td><td></td></tr>\n";
        if (m.delta_e_max) {
            h << "<tr><td>largest CIEDE2000</td><td class=\"n\">" << number(*m.delta_e_max) << " ("
              << m.delta_e_pixels << " pixels above)</td><td>max " << optional_text(t.max_delta_e)
              << "</td></tr>\n";
        }
        h << "<tr><td>clusters</td><td class=\"n\">" << m.clusters << "</td><td>";
        for (const compare::Cluster& c : m.largest) {
            h << c.pixels << " px in " << c.width << "x" << c.height << "+" << c.x << "+" << c.y
              << (&c == &m.largest.back() ? "" : ", ");
        }
        h << "</td></tr>\n";
    }
    h << "<tr><td>threshold</td><td class=\"n\">" << number(t.threshold)
      << "</td><td></td></tr>\n</table>\n";
    return h.str();
}

}  // namespace

std::string review_tool() {
    const auto text = [](std::string_view file) {
        const std::span<const unsigned char> bytes = embedded::review_web(file);
        return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    };
    return "<style>" + text("review.css") + "</style>\n" + std::string(kReviewMarker) +
           "\n<script>" + text("review.js") + "</script>\n";
}

std::string base64(std::span<const std::byte> bytes) {
    static constexpr char kDigits[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 3 <= bytes.size(); i += 3) {
        const unsigned v = (std::to_integer<unsigned>(bytes[i]) << 16) |
                           (std::to_integer<unsigned>(bytes[i + 1]) << 8) |
                           std::to_integer<unsigned>(bytes[i + 2]);
        out += kDigits[v >> 18], out += kDigits[(v >> 12) & 63], out += kDigits[(v >> 6) & 63],
            out += kDigits[v & 63];
    }
    if (const std::size_t rest = bytes.size() - i) {
        unsigned v = std::to_integer<unsigned>(bytes[i]) << 16;
        if (rest == 2) v |= std::to_integer<unsigned>(bytes[i + 1]) << 8;
        out += kDigits[v >> 18], out += kDigits[(v >> 12) & 63];
        out += rest == 2 ? kDigits[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

std::string xml_escape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (const char ch : text) {
        const auto u = static_cast<unsigned char>(ch);
        switch (ch) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                if ((u < 0x20 && ch != '\n' && ch != '\t') || u == 0x7f) {
                    out += "\xEF\xBF\xBD";
                } else {
                    out += ch;
                }
        }
    }
    return out;
}

namespace {

/// Which kind of failure the review tool groups a case under (empty unless failed).
std::string failure_kind(const CaseResult& r) {
    if (r.status != Status::failed) return "";
    if (r.failure != Failure::mismatch) return std::string(kFailureNames.name_of(r.failure));
    for (const std::string& d : r.details) {
        if (d.starts_with("fails: SSIM")) return "ssim";
    }
    for (const std::string& d : r.details) {
        if (d.starts_with("fails: ") && d.find("CIEDE2000") != std::string::npos) return "delta-e";
    }
    return "pixels";
}

/// One row of the HTML report's table of cases.
std::string html_row(const CaseResult& r) {
    std::ostringstream h;
    const bool shown = r.status != Status::passed;
    h << "<tr data-status=\"" << status_class(r.status) << "\"><td>"
      << (shown ? "<a href=\"#case-" + xml_escape(r.c->name) + "\">" : std::string())
      << xml_escape(r.c->name) << (shown ? "</a>" : "") << "</td><td class=\""
      << status_class(r.status) << "\">" << kStatusNames.name_of(r.status) << "</td><td>"
      << xml_escape(r.summary) << (r.flaky ? " <span class=\"written\">(flaky)</span>" : "")
      << (r.fingerprint_changes.empty() ? "" : " <span class=\"env\">(environment differs)</span>")
      << "</td><td class=\"n\">" << number(r.seconds, 3) << " s</td></tr>\n";
    return h.str();
}

/// A frames case's strip: one button per checked frame (failed ones marked, keyframes framed),
/// and the kept frames' images, which the review tool shows in its views when a frame is
/// clicked (assets/web/review.js).
std::string frame_strip(const CaseResult& r) {
    if (r.frames.empty()) return "";
    std::ostringstream h;
    int failed = 0;
    for (const FrameResult& f : r.frames) failed += !f.passed;
    h << "<div class=\"strip\" data-frame-count=\"" << r.frame_count << "\"><span>frames ("
      << r.frames.size() << " checked of " << r.frame_count << ", " << failed << " failed):</span>";
    for (const FrameResult& f : r.frames) {
        const bool images = !f.actual_png.empty();
        h << "<button type=\"button\" class=\"frame " << (f.passed ? "passed" : "failed")
          << (f.keyframe ? " key" : "") << (images ? " shown" : "") << "\" data-frame=\"" << f.index
          << "\" data-passed=\"" << (f.passed ? "true" : "false") << "\" title=\"frame " << f.index
          << (f.keyframe ? " (keyframe)" : "") << ": " << xml_escape(f.summary) << "\">" << f.index
          << "</button>";
    }
    h << "</div>\n<div class=\"frame-images\" hidden>\n";
    for (const FrameResult& f : r.frames) {
        if (f.actual_png.empty()) continue;
        h << "<div data-frame=\"" << f.index << "\">";
        const std::pair<const char*, const std::vector<std::byte>*> roles[] = {
            {"expected", &f.expected_png}, {"actual", &f.actual_png}, {"diff", &f.diff_png}};
        for (const auto& [role, png] : roles) {
            if (png->empty()) continue;
            h << "<img alt=\"frame " << f.index << " " << role << "\" data-frame-role=\"" << role
              << "\" src=\"" << data_uri(*png) << "\">";
        }
        h << "</div>\n";
    }
    h << "</div>\n";
    return h.str();
}

/// The HTML section of a failed, written or updated case (empty for a passed one).
std::string html_section(const CaseResult& r) {
    if (r.status == Status::passed) return "";
    std::ostringstream h;
    const Case& c = *r.c;
    h << "<section class=\"" << status_class(r.status) << "\" id=\"case-" << xml_escape(c.name)
      << "\" data-case=\"" << xml_escape(c.name) << "\" data-kind=\"" << failure_kind(r)
      << "\" data-clusters=\"[";
    if (r.metrics) {
        for (const compare::Cluster& b : r.metrics->largest) {
            h << (&b == &r.metrics->largest.front() ? "" : ",") << "[" << b.x << "," << b.y << ","
              << b.width << "," << b.height << "]";
        }
    }
    h << "]\">\n<h2>" << xml_escape(c.name) << " <span class=\"" << status_class(r.status) << "\">"
      << kStatusNames.name_of(r.status) << "</span></h2>\n<p>" << xml_escape(r.summary)
      << "</p>\n<p>" << xml_escape(c.source_text()) << "<br>baseline <code>"
      << xml_escape(r.baseline.string()) << "</code>"
      << (r.baseline_set.empty() ? ""
                                 : " (set <code>" + xml_escape(r.baseline_set) + "</code>" +
                                       (r.baseline_fallback ? ", a fallback" : "") + ")")
      << (r.hash_baseline ? ", pixel hash stored" : "") << " (" << xml_escape(c.where) << ")</p>\n";
    if (!r.fingerprint_changes.empty()) {
        h << "<p class=\"env\">The rendering environment differs from the one the baseline "
             "was written in:</p><ul>";
        for (const std::string& d : r.fingerprint_changes) h << "<li>" << xml_escape(d) << "</li>";
        h << "</ul>\n";
    } else if (r.status == Status::failed && r.failure == Failure::mismatch &&
               !r.fingerprint_stored) {
        h << "<p>No fingerprint is stored for this baseline.</p>\n";
    }
    if (!r.details.empty()) {
        h << "<pre>";
        for (const std::string& d : r.details) h << xml_escape(d) << "\n";
        h << "</pre>\n";
    }
    h << metrics_table(r);
    h << frame_strip(r);
    const bool updated = r.status == Status::updated;
    h << "<div class=\"images\">\n"
      << figure(updated                       ? "old baseline"
                : r.status == Status::written ? "new baseline"
                                              : "expected",
                "expected", r.expected_png,
                r.failure == Failure::missing_baseline ? "no baseline" : "none")
      << figure(updated ? "new baseline" : "actual", "actual", r.actual_png, "no image")
      << figure("diff", "diff", r.diff_png, "no diff image") << "</div>\n";
    if (!r.actual_file.empty()) {
        h << "<p>Kept: <code>" << xml_escape(r.actual_file.filename().string()) << "</code>";
        if (!r.diff_file.empty())
            h << ", <code>" << xml_escape(r.diff_file.filename().string()) << "</code>";
        h << " next to this report.</p>\n";
    }
    h << "</section>\n";
    return h.str();
}

}  // namespace

std::string html_report(const Manifest& m, const RunParams& params, const RunSummary& s) {
    std::ostringstream h;
    const std::string title = "golden: " + m.path.filename().string() + " - " +
                              std::to_string(s.failed) + " failed of " +
                              std::to_string(s.results.size());
    h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
      << xml_escape(title) << "</title>\n<style>" << kReportCss << "</style>\n</head>\n<body>\n<h1>"
      << xml_escape(title) << "</h1>\n<p>Manifest <code>" << xml_escape(m.path.string())
      << "</code>; " << s.passed << " passed, <span class=\"failed\">" << s.failed
      << " failed</span>, " << s.written << " written, " << s.updated << " updated; --update "
      << kUpdateModeNames.name_of(params.update)
      << (params.ci ? ", CI set (missing baselines fail)" : "") << ".</p>\n";
    const Fingerprint& f = params.fingerprint;
    h << "<table><tr><th colspan=\"2\">rendering environment of this run</th></tr>\n"
      << "<tr><td>phasespace</td><td>" << xml_escape(f.phasespace) << "</td></tr>\n"
      << "<tr><td>backend</td><td>" << xml_escape(f.backend) << "</td></tr>\n"
      << "<tr><td>GL_RENDERER</td><td>" << xml_escape(f.gl_renderer) << "</td></tr>\n"
      << "<tr><td>GL_VERSION</td><td>" << xml_escape(f.gl_version) << "</td></tr>\n"
      << "<tr><td>GLSL</td><td>" << xml_escape(f.glsl) << "</td></tr>\n</table>\n";
    h << "<table><tr><th>case</th><th>status</th><th>result</th><th>time</th></tr>\n";
    for (const CaseResult& r : s.results) h << html_row(r);
    h << "</table>\n";
    for (const CaseResult& r : s.results) h << html_section(r);
    h << review_tool() << "</body>\n</html>\n";
    return h.str();
}

namespace {

/// One <testcase> of the JUnit report.
std::string junit_testcase(const std::string& classname, const CaseResult& r) {
    std::ostringstream x;
    x << "    <testcase classname=\"" << classname << "\" name=\"" << xml_escape(r.c->name)
      << "\" file=\"" << xml_escape(r.c->where) << "\" time=\"" << number(r.seconds, 6) << "\"";
    std::string body;
    std::string text = r.c->source_text() + "\n";
    for (const std::string& d : r.details) text += d + "\n";
    if (!r.fingerprint_changes.empty()) {
        text += "rendering environment differs from the baseline's:\n";
        for (const std::string& d : r.fingerprint_changes) text += "  " + d + "\n";
    }
    if (!r.actual_file.empty()) text += "actual: " + r.actual_file.string() + "\n";
    if (!r.diff_file.empty()) text += "diff: " + r.diff_file.string() + "\n";
    if (r.status == Status::failed) {
        std::string message = r.summary;
        if (!r.fingerprint_changes.empty()) message += " (rendering environment differs)";
        body = "      <failure type=\"" + std::string(kFailureNames.name_of(r.failure)) +
               "\" message=\"" + xml_escape(message) + "\">" + xml_escape(text) + "</failure>\n";
    } else {
        body = "      <system-out>" + xml_escape(r.summary + "\n" + text) + "</system-out>\n";
    }
    // the attempts before the last, as Maven Surefire reports reruns
    for (const std::string& failed : r.flaky_failures) {
        body += std::string("      <") +
                (r.status == Status::failed ? "rerunFailure" : "flakyFailure") + " message=\"" +
                xml_escape(failed) + "\"/>\n";
    }
    x << ">\n" << body << "    </testcase>\n";
    return x.str();
}

}  // namespace

std::string junit_report(const Manifest& m, const RunParams& params, const RunSummary& s) {
    double total = 0;
    for (const CaseResult& r : s.results) total += r.seconds;
    std::ostringstream x;
    const std::string suite = xml_escape(m.path.string());
    const std::string counts = "tests=\"" + std::to_string(s.results.size()) + "\" failures=\"" +
                               std::to_string(s.failed) + "\" errors=\"0\" skipped=\"0\" time=\"" +
                               number(total, 6) + "\"";
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"phasespace golden\" "
      << counts << ">\n  <testsuite name=\"" << suite << "\" " << counts << ">\n    <properties>\n";
    const Fingerprint& f = params.fingerprint;
    const std::pair<const char*, const std::string*> props[] = {{"phasespace", &f.phasespace},
                                                                {"backend", &f.backend},
                                                                {"gl_renderer", &f.gl_renderer},
                                                                {"gl_version", &f.gl_version},
                                                                {"glsl", &f.glsl}};
    for (const auto& [name, value] : props) {
        x << "      <property name=\"" << name << "\" value=\"" << xml_escape(*value) << "\"/>\n";
    }
    x << "      <property name=\"update\" value=\"" << kUpdateModeNames.name_of(params.update)
      << "\"/>\n    </properties>\n";
    const std::string classname = "golden." + xml_escape(m.path.stem().string());
    for (const CaseResult& r : s.results) x << junit_testcase(classname, r);
    x << "  </testsuite>\n</testsuites>\n";
    return x.str();
}

}  // namespace phasespace::golden

namespace phasespace::golden {
namespace {

namespace fs = std::filesystem;

nlohmann::ordered_json number_or_null(double x) {
    if (!std::isfinite(x)) return nullptr;
    return x;
}

nlohmann::ordered_json fingerprint_json(const Fingerprint& f) {
    return {{"phasespace", f.phasespace},
            {"backend", f.backend},
            {"gl_renderer", f.gl_renderer},
            {"gl_version", f.gl_version},
            {"glsl", f.glsl}};
}

/// file=..,line=.. of "path:line:column".
std::string annotation_place(const std::string& where) {
    const std::size_t col = where.rfind(':');
    const std::size_t line = col == std::string::npos ? col : where.rfind(':', col - 1);
    if (line == std::string::npos) return "file=" + where;
    return "file=" + where.substr(0, line) + ",line=" + where.substr(line + 1, col - line - 1) +
           ",col=" + where.substr(col + 1);
}

/// GitHub's escaping of workflow-command data (%, CR, LF) and properties (also : and ,).
std::string escape_data(const std::string& s, bool property) {
    std::string out;
    for (const char c : s) {
        if (c == '%')
            out += "%25";
        else if (c == '\r')
            out += "%0D";
        else if (c == '\n')
            out += "%0A";
        else if (property && c == ':')
            out += "%3A";
        else if (property && c == ',')
            out += "%2C";
        else
            out += c;
    }
    return out;
}

}  // namespace

std::string json_report(const Manifest& m, const RunParams& params, const RunSummary& s) {
    nlohmann::ordered_json cases = nlohmann::ordered_json::array();
    const std::string classname = "golden." + xml_escape(m.path.stem().string());
    for (const CaseResult& r : s.results) {
        nlohmann::ordered_json kept = nlohmann::ordered_json::array();
        for (const fs::path& f : {r.actual_file, r.diff_file}) {
            if (!f.empty()) kept.push_back(f.filename().string());
        }
        nlohmann::ordered_json metrics = nullptr;
        if (r.metrics) {
            const Metrics& x = *r.metrics;
            metrics = {
                {"width", x.width},
                {"height", x.height},
                {"identical", x.identical},
                {"compared_pixels", x.compared_pixels},
                {"diff_pixels", x.diff_pixels},
                {"aa_pixels", x.aa_pixels},
                {"diff_ratio", x.diff_ratio},
                {"rms", x.rms},
                {"psnr_db", x.identical ? nlohmann::ordered_json(nullptr) : number_or_null(x.psnr)},
                {"ssim",
                 x.ssim ? nlohmann::ordered_json(*x.ssim) : nlohmann::ordered_json(nullptr)},
                {"delta_e_max", x.delta_e_max ? nlohmann::ordered_json(*x.delta_e_max)
                                              : nlohmann::ordered_json(nullptr)}};
        }
        cases.push_back(
            {{"name", r.c->name},
             {"where", r.c->where},
             {"status", kStatusNames.name_of(r.status)},
             {"failure", r.failure == Failure::none
                             ? nlohmann::ordered_json(nullptr)
                             : nlohmann::ordered_json(kFailureNames.name_of(r.failure))},
             {"summary", r.summary},
             {"details", r.details},
             {"baseline", r.baseline.string()},
             {"baseline_set", r.baseline_set.empty() ? nlohmann::ordered_json(nullptr)
                                                     : nlohmann::ordered_json(r.baseline_set)},
             {"baseline_fallback", r.baseline_fallback},
             {"attempts", r.attempts},
             {"flaky", r.flaky},
             {"flaky_failures", r.flaky_failures},
             {"environment_changes", r.fingerprint_changes},
             {"seconds", r.seconds},
             {"metrics", metrics},
             // the report's own fragments, for golden merge-reports
             {"html_row", html_row(r)},
             {"html_section", html_section(r)},
             {"junit_testcase", junit_testcase(classname, r)},
             {"kept", kept},
             {"frames", [&] {
                  if (!r.c->frames_case()) return nlohmann::ordered_json(nullptr);
                  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
                  for (const FrameResult& f : r.frames) {
                      frames.push_back({{"frame", f.index},
                                        {"passed", f.passed},
                                        {"keyframe", f.keyframe},
                                        {"summary", f.summary}});
                  }
                  return nlohmann::ordered_json{{"count", r.frame_count}, {"checked", frames}};
              }()}});
    }
    const nlohmann::ordered_json j = {
        {"manifest", m.path.string()},
        {"manifest_absolute", fs::absolute(m.path).lexically_normal().string()},
        {"title", m.path.filename().string()},
        {"shard", params.shard_count > 1
                      ? nlohmann::ordered_json(std::to_string(params.shard_index) + "/" +
                                               std::to_string(params.shard_count))
                      : nlohmann::ordered_json(nullptr)},
        {"update", kUpdateModeNames.name_of(params.update)},
        // where `golden approve` writes: the set this run wrote new baselines to
        {"baseline_write_set",
         m.baselines.empty()
             ? nlohmann::ordered_json(nullptr)
             : nlohmann::ordered_json(params.baseline_set.empty()
                                          ? baseline_set_chain(params.fingerprint).front()
                                          : params.baseline_set)},
        {"fingerprint", fingerprint_json(params.fingerprint)},
        {"cases_run", s.results.size()},
        {"passed", s.passed},
        {"failed", s.failed},
        {"written", s.written},
        {"updated", s.updated},
        {"flaky", s.flaky},
        {"exit_code", s.exit_code()},
        {"cases", cases},
    };
    return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::string github_annotations(const Manifest& m, const RunSummary& s) {
    (void)m;
    std::string out;
    for (const CaseResult& r : s.results) {
        if (r.status != Status::failed && !r.flaky) continue;
        const bool failed = r.status == Status::failed;
        std::string message = r.summary;
        for (const std::string& d : failed ? r.details : r.flaky_failures) message += "\n" + d;
        if (!r.fingerprint_changes.empty()) {
            message += "\nrendering environment differs from the baseline's";
        }
        out += std::string(failed ? "::error " : "::warning ") +
               escape_data(annotation_place(r.c->where), false) + ",title=" +
               escape_data("golden " + r.c->name + (failed ? " failed" : " is flaky"), true) +
               "::" + escape_data(message, false) + "\n";
    }
    return out;
}

}  // namespace phasespace::golden
