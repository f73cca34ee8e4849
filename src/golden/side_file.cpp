#include "golden/side_file.h"

#include "core/bounded_read.h"
#include "golden/manifest.h"
#include "toml/guard.h"

namespace phasespace::golden {

std::string where(const std::filesystem::path& path, const toml::source_region& r) {
    return path.string() + ":" + std::to_string(r.begin.line) + ":" +
           std::to_string(r.begin.column);
}

std::optional<toml::table> read_side_file(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return std::nullopt;
    const std::string text = read_bounded(path, InputKind::manifest);
    if (const std::optional<tomlio::TomlHazard> h = tomlio::find_toml_hazard(text)) {
        throw ManifestError(path.string() + ":" + std::to_string(h->line) + ":" +
                            std::to_string(h->column) + ": " + h->what);
    }
    try {
        return toml::parse(text, std::string_view(path.string()));
    } catch (const toml::parse_error& e) {
        throw ManifestError(where(path, e.source()) + ": " + std::string(e.description()));
    }
}

}  // namespace phasespace::golden
