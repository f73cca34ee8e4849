// fingerprint.toml: one table per case, [case.NAME] with the fingerprint's fields.
#include "golden/fingerprint.h"

#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "golden/manifest.h"
#include "golden/side_file.h"
#include "io/atomic_file.h"
#include "toml/include.h"
#include "toml/text.h"

namespace phasespace::golden {
namespace {

struct Field {
    const char* key;
    std::string Fingerprint::*member;
};
constexpr Field kFields[] = {{"phasespace", &Fingerprint::phasespace},
                             {"backend", &Fingerprint::backend},
                             {"gl_renderer", &Fingerprint::gl_renderer},
                             {"gl_version", &Fingerprint::gl_version},
                             {"glsl", &Fingerprint::glsl}};

}  // namespace

std::vector<std::string> fingerprint_differences(const Fingerprint& stored,
                                                 const Fingerprint& current) {
    std::vector<std::string> out;
    for (const Field& f : kFields) {
        const std::string& a = stored.*f.member;
        const std::string& b = current.*f.member;
        if (a != b) {
            out.push_back(std::string(f.key) + " '" + (a.empty() ? "?" : a) + "' -> '" +
                          (b.empty() ? "?" : b) + "'");
        }
    }
    return out;
}

Fingerprints read_fingerprints(const std::filesystem::path& path) {
    const std::optional<toml::table> file = read_side_file(path);
    if (!file) return {};
    const toml::table& root = *file;
    Fingerprints out;
    const toml::node* cases = root.get("case");
    if (!cases) return out;
    if (!cases->is_table()) {
        throw ManifestError(where(path, cases->source()) + ": case: expected a table");
    }
    for (auto&& [name, node] : *cases->as_table()) {
        const auto* t = node.as_table();
        if (!t) throw ManifestError(where(path, node.source()) + ": expected a table");
        Fingerprint fp;
        for (const Field& f : kFields) {
            if (const auto* s = t->get_as<std::string>(f.key)) fp.*f.member = s->get();
        }
        out[std::string(name.str())] = fp;
    }
    return out;
}

void write_fingerprints(const std::filesystem::path& path, const Fingerprints& fingerprints) {
    std::string text =
        "# The rendering environment each baseline was written in (phasespace golden run).\n";
    for (const auto& [name, fp] : fingerprints) {
        text += "\n[case." + tomlio::toml_string(name) + "]\n";
        for (const Field& f : kFields) {
            text += std::string(f.key) + " = " + tomlio::toml_string(fp.*f.member) + "\n";
        }
    }
    io::AtomicFile file(path, io::InputReplace::allowed);  // read at the start of the run
    file.write(text);
    file.commit();
}

}  // namespace phasespace::golden
