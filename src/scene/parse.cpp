// Scene files: TOML text -> validated Scene, with every error pointing at its key. The tables
// are read in order (parse_*.cpp), each seeing the ones before it, then the whole is validated.

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/text.h"
#include "scene/parse_impl.h"
#include "scene/scene.h"
#include "toml/guard.h"
#include "toml/include.h"

namespace phasespace::scene {
namespace {

using detail::Reader;
using detail::Table;

constexpr std::string_view kTopKeys[] = {"figure", "model", "initial", "sim", "panel", "animation"};

Scene convert(const Reader& r, const toml::table& root, const std::filesystem::path& source) {
    for (auto&& [k, v] : root) {
        if (std::find(std::begin(kTopKeys), std::end(kTopKeys), k.str()) != std::end(kTopKeys)) {
            continue;
        }
        const toml::source_region& reg = k.source().path ? k.source() : v.source();
        r.fail(reg, detail::shown_key(k.str()),
               std::string(v.is_table() ? "unknown table" : "unknown key") +
                   " (allowed at the top level: [figure], [model], [initial], [sim], [[panel]], "
                   "[animation])");
    }
    Scene scene;
    scene.source = source;
    scene.figure = detail::read_figure(r, r.table(root.get("figure"), "figure"));
    scene.model = detail::read_model(r, r.table(root.get("model"), "model"));
    const Table initial = r.table(root.get("initial"), "initial");
    scene.initial = detail::read_initial(r, initial, scene.model);
    const Table sim_table = r.table(root.get("sim"), "sim");
    scene.sim = detail::read_sim(r, sim_table);
    std::vector<Table> panel_tables;
    if (const toml::node* n = root.get("panel")) {
        const toml::array* a = n->as_array();
        if (!a || !a->is_array_of_tables()) {
            if (!(a && a->empty())) r.expected(*n, "panel", "an array of tables ([[panel]])");
        }
        for (std::size_t i = 0; i < a->size(); ++i) {
            const Table& t = panel_tables.emplace_back(
                Table{(*a)[i].as_table(), "panel[" + std::to_string(i) + "]"});
            scene.panels.push_back(detail::read_panel(r, t, scene));
        }
    }
    if (const toml::node* n = root.get("animation")) {
        scene.animation = detail::read_animation(r, r.table(n, "animation"));
    }
    detail::validate_runs(r, sim_table, initial, panel_tables, scene);
    return scene;
}

}  // namespace

Scene parse_scene(std::string_view toml_text, const std::filesystem::path& source,
                  const std::vector<std::string>& overrides) {
    const std::string name = source.empty() ? "<string>" : source.string();
    if (const std::optional<tomlio::TomlHazard> h = tomlio::find_toml_hazard(toml_text)) {
        throw InvalidInput(one_line(name + ":" + std::to_string(h->line) + ":" +
                                    std::to_string(h->column) + ": " + h->what));
    }
    toml::table root;
    try {
        root = toml::parse(toml_text, std::string_view(name));
    } catch (const toml::parse_error& e) {
        throw InvalidInput(
            one_line(detail::where(e.source(), name) + ": " + std::string(e.description())));
    }
    try {
        for (const std::string& o : overrides) detail::apply_override(root, o);
        return convert(Reader(name), root,
                       source.empty() ? std::filesystem::path("<string>") : source);
    } catch (const InvalidInput& e) {
        // keys and overrides may hold any character; the message stays one line
        throw InvalidInput(one_line(e.what()));
    }
}

}  // namespace phasespace::scene
