// [figure]: the image's size, theme, panel grid and output name.

#include <cmath>
#include <string>

#include "core/format.h"
#include "core/limits.h"
#include "scene/names.h"
#include "scene/parse_impl.h"

namespace phasespace::scene::detail {
namespace {

constexpr int kMinPixels = 16, kMaxPixels = 16384;
constexpr int kMaxGrid = 64;  ///< figure rows, columns

constexpr std::string_view kFigureKeys[] = {"title",   "subtitle", "width",   "height",
                                            "scale",   "theme",    "samples", "rows",
                                            "columns", "share_x",  "share_y", "output"};

void check_output_name(const Reader& r, const toml::node& n, const std::string& key,
                       const std::string& name) {
    for (const char ch : name) {
        const auto u = static_cast<unsigned char>(ch);
        if (u < 0x20 || u == 0x7f) {
            r.fail(n, key, "a control character (NUL, newline, ...) in the file name");
        }
    }
    if (name.size() < 4 || !name.ends_with(".png")) {
        std::string shown = name.size() > 64 ? name.substr(0, 64) + "..." : name;
        r.fail(n, key, "expected a file name ending in .png, got \"" + shown + "\"");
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
