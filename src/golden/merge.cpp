#include "golden/merge.h"

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "core/bounded_read.h"
#include "core/error.h"
#include "golden/report.h"
#include "io/atomic_file.h"
#include "io/gif_read.h"
#include "io/png.h"

namespace phasespace::golden {

namespace fs = std::filesystem;

int MergeSummary::exit_code() const {
    return failed ? phasespace::exit_code::differs : phasespace::exit_code::ok;
}

MergeSummary merge_reports(const std::vector<fs::path>& dirs, const fs::path& out) {
    MergeSummary m;
    std::vector<nlohmann::json> reports;
    for (const fs::path& dir : dirs) {
        const fs::path file = dir / "report.json";
        std::error_code ec;
        if (!fs::is_regular_file(file, ec)) {
            throw Error(file.string() + ": no report.json (run golden run --report " +
                            dir.string() + " first)",
                        exit_code::unreadable);
        }
        try {
            nlohmann::json j = nlohmann::json::parse(read_bounded(file, InputKind::manifest));
            if (!j.is_object() || !j.contains("cases") || !j["cases"].is_array()) {
                throw Error(file.string() + ": not a golden report.json", exit_code::unreadable);
            }
            reports.push_back(std::move(j));
        } catch (const nlohmann::json::exception& e) {
            throw Error(file.string() + ": not a golden report.json: " + e.what(),
                        exit_code::unreadable);
        }
    }
    m.reports = int(reports.size());
    std::error_code made;
    fs::create_directories(out, made);
    std::ostringstream rows, sections, testsuites, sources;
    nlohmann::ordered_json cases = nlohmann::ordered_json::array();
    double total_seconds = 0;
    for (std::size_t k = 0; k < reports.size(); ++k) {
        const nlohmann::json& r = reports[k];
        const auto count = [&](const char* key) { return r.value(key, 0); };
        m.passed += count("passed"), m.failed += count("failed"), m.written += count("written");
        m.updated += count("updated"), m.flaky += count("flaky");
        m.cases += int(r["cases"].size());
        const std::string shard = r["shard"].is_string() ? r["shard"].get<std::string>() : "";
        const nlohmann::json& f = r["fingerprint"];
        sources << "<tr><td><code>" << xml_escape(dirs[k].string()) << "</code></td><td>"
                << xml_escape(r.value("manifest", "")) << "</td><td>"
                << (shard.empty() ? "-" : xml_escape(shard)) << "</td><td>" << count("passed")
                << " passed, " << count("failed") << " failed</td><td>"
                << xml_escape(f.value("backend", "")) << ", "
                << xml_escape(f.value("gl_renderer", "")) << ", "
                << xml_escape(f.value("gl_version", "")) << "</td></tr>\n";
        double seconds = 0;
        std::string testcases;
        int failures = 0;
        for (const nlohmann::json& c : r["cases"]) {
            rows << c.value("html_row", "");
            sections << c.value("html_section", "");
            testcases += c.value("junit_testcase", "");
            seconds += c.value("seconds", 0.0);
            failures += c.value("status", "") == "failed";
            // the kept images go next to the merged report
            if (c.contains("kept")) {
                for (const nlohmann::json& name : c["kept"]) {
                    const fs::path from = dirs[k] / name.get<std::string>();
                    std::error_code ec;
                    if (fs::is_regular_file(from, ec) && !fs::equivalent(dirs[k], out, ec)) {
                        io::write_file_atomic(out / name.get<std::string>(),
                                              from.extension() == ".gif"
                                                  ? io::read_gif_bytes(from)
                                                  : io::read_png_bytes(from));
                    }
                }
            }
            nlohmann::ordered_json copy;
            for (auto it = c.begin(); it != c.end(); ++it) {
                if (it.key() != "html_row" && it.key() != "html_section") copy[it.key()] = *it;
            }
            cases.push_back(std::move(copy));
        }
        total_seconds += seconds;
        std::ostringstream t;
        t.precision(6);
        t << seconds;
        testsuites << "  <testsuite name=\""
                   << xml_escape(r.value("manifest", "") + (shard.empty() ? "" : " shard " + shard))
                   << "\" tests=\"" << r["cases"].size() << "\" failures=\"" << failures
                   << "\" errors=\"0\" skipped=\"0\" time=\"" << t.str() << "\">\n"
                   << testcases << "  </testsuite>\n";
    }
    const std::string title = "golden: " + std::to_string(m.reports) + " reports merged - " +
                              std::to_string(m.failed) + " failed of " + std::to_string(m.cases);
    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
      << xml_escape(title) << "</title>\n<style>" << kReportCss << "</style>\n</head>\n<body>\n<h1>"
      << xml_escape(title) << "</h1>\n<p>" << m.passed << " passed, <span class=\"failed\">"
      << m.failed << " failed</span>, " << m.written << " written, " << m.updated << " updated, "
      << m.flaky << " flaky.</p>\n"
      << "<table><tr><th>report</th><th>manifest</th><th>shard</th><th>result</th>"
         "<th>rendering environment</th></tr>\n"
      << sources.str() << "</table>\n"
      << "<table><tr><th>case</th><th>status</th><th>result</th><th>time</th></tr>\n"
      << rows.str() << "</table>\n"
      << sections.str() << review_tool() << "</body>\n</html>\n";
    std::ostringstream total;
    total.precision(6);
    total << total_seconds;
    const std::string junit =
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites "
        "name=\"phasespace golden\" tests=\"" +
        std::to_string(m.cases) + "\" failures=\"" + std::to_string(m.failed) +
        "\" errors=\"0\" skipped=\"0\" time=\"" + total.str() + "\">\n" + testsuites.str() +
        "</testsuites>\n";
    const nlohmann::ordered_json j = {
        {"merged", dirs.size()}, {"cases_run", m.cases},       {"passed", m.passed},
        {"failed", m.failed},    {"written", m.written},       {"updated", m.updated},
        {"flaky", m.flaky},      {"exit_code", m.exit_code()}, {"cases", cases}};
    m.html = out / "report.html", m.junit = out / "junit.xml", m.json = out / "report.json";
    io::AtomicFile hf(m.html), jf(m.junit), sf(m.json);
    hf.write(h.str());
    jf.write(junit);
    sf.write(j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n");
    hf.commit();
    jf.commit();
    sf.commit();
    return m;
}

}  // namespace phasespace::golden
