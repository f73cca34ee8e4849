// Every mark of every lecture figure reads on every theme: the built figures of all scenes in
// assets/scenes (their real series, markers, arrows, notes, colour maps and densities, not a
// sample palette), each colour composited over what the theme is seen on, held to the WCAG 2
// contrast ratio (3 for lines and marks, WCAG 2.1 non-text; 4.5 for text), computed here from
// the definition, not from plot's code.
//
// Exempt, by design and documented in assets/docs/scene-format.md: the grid (drawn by plot
// from Theme::grid, not part of a panel), filled areas (a fill shades a region; its outline, if
// any, is checked), and the translucent points of a fading trail (the trail's head is opaque and
// checked; its tail fades into the panel on purpose).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../plot/wcag.h"
#include "figure/runs.h"
#include "figure/scene_figure.h"
#include "figure_fixture.h"
#include "plot/figure.h"
#include "scene/scene.h"

namespace phasespace {
namespace {

using test::contrast;
using test::over;

/// What each theme is seen on, stated here: white for the light themes; the dark theme's own
/// background; black and the lightest dark slide (#303030) for transparent-dark.
std::vector<plot::Color> slides(const std::string& theme) {
    if (theme == "transparent-dark")
        return {{0, 0, 0, 1}, {48 / 255.0f, 48 / 255.0f, 48 / 255.0f, 1}};
    return {{1, 1, 1, 1}};  // the dark theme's background is opaque: the slide does not show
}

struct Worst {
    double ratio = 1e9;
    std::string what;
    int checked = 0;
};

/// Every colour a figure's marks are drawn in, with what it is (for the message) and the
/// contrast it needs; `theme` for the colour of notes without their own.
struct Mark {
    plot::Color color;
    std::string what;
    double need;
};

std::vector<Mark> marks(const plot::Figure& f, const plot::Theme& theme) {
    std::vector<Mark> out;
    for (std::size_t p = 0; p < f.panels.size(); ++p) {
        const plot::Panel& panel = f.panels[p];
        const std::string at = "panel " + std::to_string(p) + " ";
        for (const plot::Series& s : panel.series) {
            const std::string name = at + "series '" + s.label + "'";
            if (s.colors.empty()) {
                out.push_back({s.color, name, 3.0});
                continue;
            }
            // a fading trail: its newest point is the mark; the rest fades into the panel
            out.push_back({s.colors.back(), name + " (trail head)", 3.0});
        }
        for (const plot::Arrow& a : panel.arrows) out.push_back({a.color, at + "arrow", 3.0});
        for (const plot::Fill& fl : panel.fills)
            if (fl.outline) out.push_back({fl.outline->color, at + "fill outline", 3.0});
        for (const plot::Note& n : panel.notes)
            out.push_back({n.color.value_or(theme.text), at + "note '" + n.text + "'", 4.5});
        if (panel.density) {
            // every colour level a count can take (plot::density_level's 1 ... 256)
            for (int level = 1; level <= 256; ++level)
                out.push_back({plot::map_color(theme, (level - 1) / 255.0),
                               at + "density colour levels", 3.0});
        }
    }
    return out;
}

/// Markers read when their fill or their outline does.
void check_markers(const plot::Figure& f, const plot::Color ground, Worst& worst,
                   const std::string& where) {
    for (std::size_t p = 0; p < f.panels.size(); ++p)
        for (const plot::Markers& m : f.panels[p].markers) {
            const plot::Color fill = over(m.style.fill, ground);
            const plot::Color line = over(m.style.outline, ground);
            const double r = m.style.outline_width > 0
                                 ? std::max(contrast(fill, ground), contrast(line, ground))
                                 : contrast(fill, ground);
            ++worst.checked;
            if (r < worst.ratio) {
                worst.ratio = r;
                worst.what = where + ": panel " + std::to_string(p) + " markers '" + m.label + "'";
            }
        }
}

class Contrast : public ::testing::TestWithParam<const char*> {};

TEST_P(Contrast, EveryMarkOfEveryLectureFigureReadsOnThisTheme) {
    const std::string theme_name = GetParam();
    Worst worst;
    std::map<std::string, double> failures;  // what -> the lowest contrast it has
    const std::filesystem::path dir = test::scene_file("");
    std::vector<std::filesystem::path> scenes;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().extension() == ".toml") scenes.push_back(e.path());
    std::sort(scenes.begin(), scenes.end());
    ASSERT_GE(scenes.size(), 20u);
    for (const std::filesystem::path& file : scenes) {
        // small and short: colours do not depend on the size; a cheap ensemble
        const scene::Scene s = scene::load_scene(
            file, {"figure.theme=\"" + theme_name + "\"", "figure.width=640", "figure.height=360"});
        const plot::Theme theme = figure::scene_theme(s);
        const figure::SceneFigure built = figure::build_scene_figure(s, figure::simulate_scene(s));
        for (const plot::Color slide : slides(theme_name)) {
            const plot::Color ground = over(theme.panel, over(theme.background, slide));
            const std::string where = file.filename().string();
            for (const Mark& m : marks(built.figure, theme)) {
                const double r = contrast(over(m.color, ground), ground);
                ++worst.checked;
                if (r < m.need) {
                    std::ostringstream os;
                    os << where << ": " << m.what << " < " << m.need;
                    auto& f = failures[os.str()];
                    f = f == 0 ? r : std::min(f, r);
                }
                if (r / m.need < worst.ratio) {
                    worst.ratio = r / m.need;
                    worst.what = where + ": " + m.what;
                }
            }
            Worst markers;
            check_markers(built.figure, ground, markers, where);
            worst.checked += markers.checked;
            if (markers.ratio < 3.0) failures[markers.what + " < 3"] = markers.ratio;
        }
    }
    EXPECT_GT(worst.checked, 1000);
    std::ostringstream all;
    for (const auto& [what, ratio] : failures) all << "\n  " << what << " (lowest " << ratio << ")";
    EXPECT_TRUE(failures.empty()) << failures.size() << " marks below their contrast on "
                                  << theme_name << ":" << all.str();
    std::printf("%s: %d marks checked; the tightest is %s at %.3f x its need\n", theme_name.c_str(),
                worst.checked, worst.what.c_str(), worst.ratio);
}

INSTANTIATE_TEST_SUITE_P(Themes, Contrast,
                         ::testing::Values("light", "dark", "transparent-light",
                                           "transparent-dark"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                             std::string n = p.param;
                             std::replace(n.begin(), n.end(), '-', '_');
                             return n;
                         });

}  // namespace
}  // namespace phasespace
