// [figure]: the image's size, theme, panel grid and output name.

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

#include "core/format.h"
#include "core/limits.h"
#include "scene/names.h"
#include "scene/parse_impl.h"

namespace phasespace::scene::detail {
namespace {

constexpr int kMinPixels = 16, kMaxPixels = 16384;
constexpr int kMaxGrid = 64;  ///< figure rows, columns

constexpr std::string_view kFigureKeys[] = {"title",   "subtitle", "width", "height",  "scale",
                                            "theme",   "samples",  "rows",  "columns", "share_x",
                                            "share_y", "output",   "size",  "dpi",     "format"};

/// Logical px per inch of a figure with a physical size (CSS px: 1 px = 0.75 pt).
constexpr double kPxPerInch = 96;

/// Points in one `unit` ("cm", "mm", "in", "pt"); 0 for another.
double points_per(std::string_view unit) {
    if (unit == "cm") return 72 / 2.54;
    if (unit == "mm") return 72 / 25.4;
    if (unit == "in") return 72;
    if (unit == "pt") return 1;
    return 0;
}

/// "16cm x 9cm" (cm, mm, in, pt; 'x' or U+00D7; spaces anywhere between) in points; none when
/// it is not of that form.
std::optional<std::array<double, 2>> parse_size(std::string_view text) {
    std::array<double, 2> out{};
    std::size_t at = 0;
    const auto skip = [&] {
        while (at < text.size() && text[at] == ' ') ++at;
    };
    for (int k = 0; k < 2; ++k) {
        skip();
        const std::size_t start = at;
        while (at < text.size() &&
               (std::isdigit(static_cast<unsigned char>(text[at])) || text[at] == '.')) {
            ++at;
        }
        if (at == start || at - start > 24) return std::nullopt;
        const std::string number(text.substr(start, at - start));
        char* end = nullptr;
        const double v = std::strtod(number.c_str(), &end);
        if (end != number.c_str() + number.size()) return std::nullopt;
        skip();
        const double per = at + 2 <= text.size() ? points_per(text.substr(at, 2)) : 0;
        if (per == 0) return std::nullopt;
        at += 2;
        out[static_cast<std::size_t>(k)] = v * per;
        skip();
        if (k == 0) {
            if (at < text.size() && (text[at] == 'x' || text[at] == 'X')) {
                ++at;
            } else if (text.substr(at, 2) == "\xC3\x97") {
                at += 2;
            } else {
                return std::nullopt;
            }
        }
    }
    if (at != text.size()) return std::nullopt;
    return out;
}

void check_output_name(const Reader& r, const toml::node& n, const std::string& key,
                       const std::string& name) {
    for (const char ch : name) {
        const auto u = static_cast<unsigned char>(ch);
        if (u < 0x20 || u == 0x7f) {
            r.fail(n, key, "a control character (NUL, newline, ...) in the file name");
        }
    }
    if (name.size() < 4 ||
        !(name.ends_with(".png") || name.ends_with(".pdf") || name.ends_with(".svg"))) {
        std::string shown = name.size() > 64 ? name.substr(0, 64) + "..." : name;
        r.fail(n, key, "expected a file name ending in .png, .pdf or .svg, got \"" + shown + "\"");
    }
    if (name.starts_with('/') || name.starts_with('\\')) {
        r.fail(n, key, "must be a file name in the output folder, not an absolute path");
    }
    std::size_t start = 0;
    while (start <= name.size()) {
        std::size_t end = name.find_first_of("/\\", start);
        if (end == std::string::npos) end = name.size();
        if (name.substr(start, end - start) == "..") {
            r.fail(n, key, "must stay inside the output folder (no '..' in \"" + name + "\")");
        }
        start = end + 1;
    }
}

}  // namespace

Figure read_figure(const Reader& r, const Table& t) {
    r.check_keys(t, kFigureKeys, "[figure]");
    Figure f;
    if (const auto* n = t.get("title")) f.title = r.string(*n, t.key("title"));
    if (const auto* n = t.get("subtitle")) f.subtitle = r.string(*n, t.key("subtitle"));
    const auto px = [&](const char* key, int& out) {
        if (const auto* n = t.get(key)) {
            out = static_cast<int>(r.integer_in(*n, t.key(key), kMinPixels, kMaxPixels, " px"));
        }
    };
    px("width", f.width);
    px("height", f.height);
    if (const auto* n = t.get("scale")) {
        f.scale = static_cast<float>(r.finite_in(*n, t.key("scale"), 0.25, 8));
    }
    if (const auto* n = t.get("size")) {
        const std::string key = t.key("size");
        const std::string text = r.string(*n, key);
        const auto size = parse_size(text);
        if (!size) {
            std::string what = "expected \"WIDTH x HEIGHT\" with units cm, mm, in or pt ";
            what += "(\"16cm x 9cm\"), got \"";
            what += text.substr(0, 64);
            what += '"';
            r.fail(*n, key, what);
        }
        for (const double pt : *size) {
            const double side_px = pt / 72 * kPxPerInch;
            if (!(side_px >= kMinPixels && side_px <= kMaxPixels)) {
                std::string what = "each side must be ";
                what += format_number(kMinPixels * 72 / kPxPerInch);
                what += " pt to ";
                what += format_number(kMaxPixels * 72 / kPxPerInch);
                what += " pt, got ";
                what += format_number(std::round(pt * 1000) / 1000);
                what += " pt";
                r.fail(*n, key, what);
            }
        }
        f.size_pt = size;
        f.width = static_cast<int>(std::lround((*size)[0] / 72 * kPxPerInch));
        f.height = static_cast<int>(std::lround((*size)[1] / 72 * kPxPerInch));
    }
    if (const auto* n = t.get("dpi")) {
        if (t.get("scale")) r.fail(*n, t.key("dpi"), "give figure.dpi or figure.scale, not both");
        f.dpi = r.finite_in(*n, t.key("dpi"), 24, 768);
        f.scale = static_cast<float>(*f.dpi / kPxPerInch);
    }
    if (const auto* n = t.get("format")) f.format = r.choice(*n, t.key("format"), kFormatNames);
    const double out_w = f.width * static_cast<double>(f.scale);
    const double out_h = f.height * static_cast<double>(f.scale);
    if (out_w > kMaxPixels || out_h > kMaxPixels) {
        const std::string what = "width x scale and height x scale must be <= 16384 px, got " +
                                 format_number(out_w) + " x " + format_number(out_h) + " px";
        if (const auto* n = t.get("scale")) r.fail(*n, t.key("scale"), what);
        r.fail(t, what);
    }
    if (!limits::png_encodable(std::lround(out_w), std::lround(out_h))) {
        const std::string what = "an image of " + format_number(std::lround(out_w)) + " x " +
                                 format_number(std::lround(out_h)) +
                                 " px is over the PNG encoder's limit of " +
                                 format_bytes(static_cast<double>(limits::kMaxPngRawBytes + 1)) +
                                 " of pixels (4 bytes each); use a smaller width, height or scale";
        if (const auto* n = t.get("scale")) r.fail(*n, t.key("scale"), what);
        if (const auto* n = t.get("width")) r.fail(*n, t.key("width"), what);
        r.fail(t, what);
    }
    if (const auto* n = t.get("theme")) f.theme = r.choice(*n, t.key("theme"), kThemeNames);
    if (const auto* n = t.get("samples")) {
        f.samples = static_cast<int>(r.integer(*n, t.key("samples")));
        if (f.samples != 1 && f.samples != 4) {
            r.fail(*n, t.key("samples"), "must be 1 or 4, got " + std::to_string(f.samples));
        }
    }
    if (const auto* n = t.get("rows")) {
        f.rows = static_cast<int>(r.integer_in(*n, t.key("rows"), 0, kMaxGrid));
    }
    if (const auto* n = t.get("columns")) {
        f.columns = static_cast<int>(r.integer_in(*n, t.key("columns"), 0, kMaxGrid));
    }
    if (const auto* n = t.get("share_x")) f.share_x = r.boolean(*n, t.key("share_x"));
    if (const auto* n = t.get("share_y")) f.share_y = r.boolean(*n, t.key("share_y"));
    if (const auto* n = t.get("output")) {
        f.output = r.string(*n, t.key("output"));
        check_output_name(r, *n, t.key("output"), f.output);
    }
    return f;
}

}  // namespace phasespace::scene::detail
