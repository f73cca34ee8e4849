#include "app/render_options.h"

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "scene/cost.h"

namespace phasespace::app {

void add_backend_option(CLI::App& command, render::Backend& backend) {
    std::vector<std::string> names;
    std::string list;
    for (const auto& entry : render::backend_names) {
        names.emplace_back(entry.name);
        list += list.empty() ? "" : "|";
        list += entry.name;
    }
    command
        .add_option_function<std::string>(
            "--backend",
            [&backend](const std::string& name) { backend = render::parse_backend(name); },
            "GL context backend: auto (OSMesa if built, else EGL), osmesa or egl")
        ->check(CLI::IsMember(names))
        ->type_name(list)
        ->default_str("auto");
}

void add_samples_option(CLI::App& command, int& samples) {
    command.add_option("--samples", samples, "samples per pixel: 1, or 4 for 4x MSAA")
        ->check(CLI::IsMember({1, 4}))
        ->default_str("1");
}

void add_asset_flags(CLI::App& command, AssetFlags& flags) {
    command.add_option("--font", flags.font, "A TrueType font for all text (default: DejaVu Sans)");
    command.add_option("--shader-dir", flags.shader_dir,
                       "A folder of GLSL sources replacing the embedded shaders (default: "
                       "$PHASESPACE_SHADER_DIR if set)");
}

figure::RenderOverrides render_overrides(const AssetFlags& flags) {
    figure::RenderOverrides r;
    if (flags.font) r.font = *flags.font;
    // checked before anything renders, so that a missing folder is one error, not one per image
    const char* env = std::getenv("PHASESPACE_SHADER_DIR");
    const std::string dir = flags.shader_dir ? *flags.shader_dir : env ? env : "";
    std::error_code ec;
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
        throw ReadError((flags.shader_dir ? "--shader-dir " : "$PHASESPACE_SHADER_DIR ") + dir +
                        ": no such folder");
    }
    if (flags.shader_dir) r.shader_dir = *flags.shader_dir;
    return r;
}

void add_figure_flags(CLI::App& command, FigureFlags& flags) {
    std::vector<std::string> names;
    std::string help = "A physical figure size (figure.size; text keeps its size in pt):";
    for (const FigurePreset& p : figure_presets) {
        names.emplace_back(p.name);
        help += ' ';
        help += p.name;
        help += " (";
        help += p.size;
        help += ", ";
        help += p.what;
        help += ')';
    }
    command.add_option("--preset", flags.preset, help)->check(CLI::IsMember(names));
    command.add_option("--width", flags.width, "Figure width [logical px]");
    command.add_option("--height", flags.height, "Figure height [logical px]");
    command.add_option("--scale", flags.scale, "Output pixels per logical pixel (2, 3 for print)");
    command.add_option("--theme", flags.theme,
                       "light, dark, transparent-light (dark text, for white slides), "
                       "transparent-dark (light text, for dark slides); transparent = "
                       "transparent-light");
}

std::vector<FlagOverride> flag_overrides(const FigureFlags& f) {
    std::vector<FlagOverride> out;
    if (f.preset) {
        for (const FigurePreset& p : figure_presets) {
            if (*f.preset != p.name) continue;
            std::string set = "figure.size=\"";
            set += p.size;
            set += '"';
            out.push_back({set, "--preset " + *f.preset});
        }
    }
    if (f.width) out.push_back({"figure.width=" + std::to_string(*f.width), "--width"});
    if (f.height) out.push_back({"figure.height=" + std::to_string(*f.height), "--height"});
    if (f.scale) out.push_back({"figure.scale=" + std::to_string(*f.scale), "--scale"});
    if (f.theme) out.push_back({"figure.theme=\"" + *f.theme + "\"", "--theme"});
    return out;
}

std::string name_flags(const std::string& message, const std::vector<FlagOverride>& flags) {
    for (const FlagOverride& f : flags) {
        const std::string prefix = "--set " + f.set + ":";
        if (message.starts_with(prefix)) return f.flag + ":" + message.substr(prefix.size());
    }
    return message;
}

void add_budget_option(CLI::App& command, std::vector<std::string>& budgets) {
    command.add_option("--budget", budgets,
                       "Raise or lower a budget the request is checked against before any work: "
                       "work=N (spring-steps, default 1e12), memory=SIZE (default 2G), "
                       "output=SIZE (bytes written, default 16G); repeatable; the same as "
                       "--set sim.work_budget=..., sim.memory_budget, sim.output_budget");
}

void append_budget_overrides(const std::vector<std::string>& budgets,
                             std::vector<std::string>& sets) {
    for (const std::string& b : budgets) sets.push_back(scene::budget_override(b));
}

}  // namespace phasespace::app
