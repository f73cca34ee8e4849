#pragma once
// The reports of a golden run: one self-contained HTML file (images inlined as data URIs, no
// external asset) and a JUnit XML file for CI systems.

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "golden/run.h"

namespace phasespace::golden {

/// The reports' style sheet (inlined in every report.html).
extern const char* const kReportCss;

/// Where `golden review` puts its settings (the token) in a served report: before the tool.
inline constexpr std::string_view kReviewMarker = "<!--phasespace-review-->";

/// The review tool (assets/web/review.css and review.js, inlined): a viewer per case with
/// side-by-side, swipe, onion-skin, blink and diff modes, synchronised zoom and pan, failures
/// grouped by kind, keyboard navigation (assets/docs/golden.md#review).
std::string review_tool();

/// RFC 4648 base64 of `bytes` (with padding).
std::string base64(std::span<const std::byte> bytes);

/// `text` with &, <, >, " and ' escaped for HTML and XML text and attributes; control
/// characters other than tab and newline (not allowed in XML 1.0) become U+FFFD.
std::string xml_escape(std::string_view text);

/// The HTML report's text.
std::string html_report(const Manifest& manifest, const RunParams& params,
                        const RunSummary& summary);

/// The JUnit XML report's text: one testsuite, one testcase per case run, failed cases with a
/// <failure> (failures = the number of failed cases).
std::string junit_report(const Manifest& manifest, const RunParams& params,
                         const RunSummary& summary);

/// The JSON summary (`--json`, and report.json in the report folder): the run's counts and
/// fingerprint and one object per case (assets/docs/golden.md#json), one line.
std::string json_report(const Manifest& manifest, const RunParams& params,
                        const RunSummary& summary);

/// GitHub Actions workflow commands: `::error file=F,line=L,title=...::message` per failed
/// case, `::warning` per flaky one (`--annotations github`).
std::string github_annotations(const Manifest& manifest, const RunSummary& summary);

}  // namespace phasespace::golden
