// `phasespace golden run MANIFEST`: the golden-image workflow (assets/docs/golden.md): each
// case's image, made in-process from a scene or by a command, against its baseline.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <span>
#include <sstream>

#include "animation/animate.h"
#include "app/commands.h"
#include "app/options.h"
#include "app/render_options.h"
#include "core/bounded_read.h"
#include "core/error.h"
#include "core/format.h"
#include "core/process.h"
#include "core/stop.h"
#include "figure/render.h"
#include "figure/scene_figure.h"
#include "golden/baselines.h"
#include "golden/merge.h"
#include "golden/report.h"
#include "golden/run.h"
#include "io/atomic_file.h"
#include "io/png.h"
#include "render/canvas.h"
#include "render/vector.h"

namespace phasespace::app {
namespace {

namespace fs = std::filesystem;

core::StopToken g_stop;  ///< asks the run to stop: set while `golden run` runs

[[noreturn]] void usage_error(const std::string& message) {
    throw InvalidInput(message + " (see phasespace golden run --help)");
}

/// The rendering environment, as `phasespace info` reports it.
golden::Fingerprint current_fingerprint(render::Backend backend) {
    golden::Fingerprint f;
    f.phasespace = PHASESPACE_VERSION;
    try {
        render::RenderParams params;
        params.width = 16;
        params.height = 16;
        params.backend = backend;
        render::Canvas canvas(params);
        const render::GlInfo info = canvas.context().info();
        f.backend = std::string(canvas.context().backend_name());
        f.gl_renderer = info.renderer;
        f.gl_version = info.version;
        f.glsl = info.glsl_version;
    } catch (const std::exception& e) {
        f.backend = std::string("unavailable: ") + e.what();
    }
    return f;
}

/// A private temporary folder, removed with everything in it on destruction.
class TempDir {
  public:
    TempDir() {
        std::string pattern = (fs::temp_directory_path() / "phasespace-golden-XXXXXX").string();
        if (!::mkdtemp(pattern.data())) {
            throw WriteError("cannot create a temporary folder in " +
                             fs::temp_directory_path().string());
        }
        path_ = pattern;
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const fs::path& path() const { return path_; }

  private:
    fs::path path_;
};

std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (const char c : s) {
        if (c == '\'') {
            out += "'\\''";
        } else {
            out += c;
        }
    }
    return out + "'";
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos;
         at = s.find(from, at + to.size())) {
        s.replace(at, from.size(), to);
    }
    return s;
}

/// The last 64 KiB of a command's log: a command may print gigabytes, the report needs lines.
std::string read_text(const fs::path& p) { return read_tail(p, std::size_t{64} << 10); }

/// The last `lines` non-empty lines of a command's stderr, each on its own "  stderr: " line.
std::string tail_lines(const std::string& text, std::size_t lines) {
    std::vector<std::string> all;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        if (end > start) all.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    std::string out;
    for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) {
        out += "\n  stderr: " + all[i];
    }
    return out;
}

/// The extension of a case's output file (".png", ".pdf", ".svg").
std::string extension_of(golden::Output o) {
    return std::string(".") + std::string(golden::kOutputNames.name_of(o));
}

/// Makes case images: scenes rendered in-process with one SceneRenderer (with the --font and
/// --shader-dir overrides), commands run in the manifest's folder with {out} (and {phasespace})
/// replaced. A command is the manifest's own command line, so it names its own --font; a
/// --shader-dir reaches it as $PHASESPACE_SHADER_DIR. A PDF or SVG case's file is rasterised
/// into the PNG compared (pdftocairo, rsvg-convert at the case's dpi).
class CaseImages {
  public:
    /// Loads the --font now: one that cannot be read is the run's error, not every case's.
    CaseImages(render::Backend backend, const figure::RenderOverrides& overrides,
               const fs::path& manifest_dir)
        : renderer_(backend, overrides),
          shader_dir_(overrides.shader_dir.empty() ? fs::path()
                                                   : fs::absolute(overrides.shader_dir)),
          dir_(manifest_dir.empty() ? fs::path(".") : manifest_dir) {}

    std::vector<std::byte> operator()(const golden::Case& c) {
        return c.kind == golden::CaseKind::scene ? scene_image(c) : command_image(c);
    }

  private:
    /// The temporary folder, made at its first use.
    const fs::path& temp() {
        if (!temp_) temp_ = std::make_unique<TempDir>();
        return temp_->path();
    }

    /// The PNG of the PDF or SVG file `in` at the case's dpi: pdftocairo (poppler-utils) or
    /// rsvg-convert (librsvg2-bin), run as a command case is (its timeout, the stop token).
    std::vector<std::byte> rasterise(const golden::Case& c, const fs::path& in) {
        const fs::path out = temp() / (c.name + ".raster.png");
        const fs::path log = temp() / (c.name + ".raster.stderr");
        std::error_code ec;
        fs::remove(out, ec);
        const std::string dpi = format_number(c.dpi);
        core::SpawnOptions spawn;
        if (c.output == golden::Output::pdf) {
            // pdftocairo appends ".png" to the name it is given
            const fs::path stem = out.parent_path() / out.stem();
            spawn.argv = {"pdftocairo", "-png",      "-singlefile", "-r",
                          dpi,          in.string(), stem.string()};
        } else {
            spawn.argv = {"rsvg-convert", "--dpi-x", dpi,        "--dpi-y",    dpi,
                          "--format",     "png",     "--output", out.string(), in.string()};
        }
        spawn.stdout_path = log.string();
        spawn.stderr_to_stdout = true;
        spawn.own_process_group = true;
        const std::string tool = spawn.argv[0];
        core::Child child(spawn);
        const core::ChildExit exit = child.wait(c.timeout, g_stop);
        if (exit.how == core::ChildExit::How::stopped)
            throw core::Interrupted(g_stop.signal(), "the report was not written");
        const std::string stderr_tail = tail_lines(read_text(log), 8);
        if (exit.how != core::ChildExit::How::exited || exit.code != 0 || !fs::is_regular_file(out))
            throw Error(tool + " could not rasterise the " +
                        std::string(golden::kOutputNames.name_of(c.output)) + " (" +
                        exit.describe() + ")" + stderr_tail);
        std::vector<std::byte> bytes = io::read_png_bytes(out, tool + "'s PNG");
        fs::remove(out, ec);
        return bytes;
    }

    std::vector<std::byte> scene_image(const golden::Case& c) {
        if (!c.frame && c.output != golden::Output::png) {
            const scene::Scene s = scene::load_scene(c.scene, c.sets);
            const scene::Format format =
                c.output == golden::Output::pdf ? scene::Format::pdf : scene::Format::svg;
            render::VectorDocument document(figure::vector_params(format));
            renderer_.render_page(s, figure::simulate_scene(s), document);
            const std::string bytes = document.finish();
            const fs::path file = temp() / (c.name + extension_of(c.output));
            io::write_file_atomic(file,
                                  std::as_bytes(std::span<const char>(bytes.data(), bytes.size())));
            std::vector<std::byte> png = rasterise(c, file);
            std::error_code ec;
            fs::remove(file, ec);
            return png;
        }
        if (!c.frame) return io::encode_png(renderer_.render(scene::load_scene(c.scene, c.sets)));
        const scene::Scene s = animation::animation_scene(scene::load_scene(c.scene, c.sets));
        const animation::FramePlan plan = animation::plan_frames(s);
        if (*c.frame > plan.frames) {
            throw InvalidInput(c.where + ": frame " + std::to_string(*c.frame) + ": " +
                               c.scene.string() + " has " + std::to_string(plan.frames) +
                               " frames");
        }
        const std::vector<sim::BatchRun> runs = figure::simulate_scene(s, true);
        return io::encode_png(
            renderer_.render(s, figure::runs_until(s, runs, plan.time(*c.frame - 1))));
    }

    std::vector<std::byte> command_image(const golden::Case& c) {
        const fs::path out = temp() / (c.name + extension_of(c.output));
        const fs::path log = temp() / (c.name + ".stderr");
        std::error_code ec;
        fs::remove(out, ec);
        const std::string self = fs::read_symlink("/proc/self/exe", ec).string();
        std::vector<std::string> argv;
        if (!c.shell.empty()) {
            std::string line = replace_all(c.shell, "{out}", shell_quote(out.string()));
            line = replace_all(line, "{phasespace}", shell_quote(self));
            argv = {"/bin/sh", "-c", line};
        } else {
            for (const std::string& a : c.argv) {
                argv.push_back(
                    replace_all(replace_all(a, "{out}", out.string()), "{phasespace}", self));
            }
        }
        // Its own process group, so that a timeout or a stop ends the whole tree; stdin from
        // /dev/null, stdout and stderr to the log, in the manifest's folder.
        core::SpawnOptions spawn;
        spawn.argv = argv;
        spawn.working_dir = dir_.string();
        spawn.stdout_path = log.string();
        spawn.stderr_to_stdout = true;
        spawn.own_process_group = true;
        spawn.environment = child_environment();
        core::Child child(spawn);
        const core::ChildExit exit = child.wait(c.timeout, g_stop);
        if (exit.how == core::ChildExit::How::stopped) {
            fs::remove(out, ec);
            throw core::Interrupted(g_stop.signal(), "the report was not written");
        }
        const bool timed_out = exit.how == core::ChildExit::How::timed_out;
        const std::string stderr_tail = tail_lines(read_text(log), 8);
        if (timed_out) {
            throw Error("the command timed out after " + format_number(c.timeout) +
                        " s and was killed" + stderr_tail);
        }
        if (exit.how == core::ChildExit::How::signaled) {
            throw Error("the command was killed by signal " + std::to_string(exit.code) +
                        stderr_tail);
        }
        if (exit.code != 0) {
            throw Error("the command exited with status " + std::to_string(exit.code) +
                        stderr_tail);
        }
        if (!fs::is_regular_file(out)) {
            throw Error("the command exited with status 0 but wrote no file at {out}" +
                        stderr_tail);
        }
        if (c.output != golden::Output::png) {
            std::vector<std::byte> png = rasterise(c, out);
            fs::remove(out, ec);
            return png;
        }
        std::vector<std::byte> bytes;
        try {
            bytes = io::read_png_bytes(out, "{out}");
            fs::remove(out, ec);
            (void)io::decode_png(bytes, "{out}");
        } catch (const Error& e) {
            fs::remove(out, ec);
            throw Error(std::string("the command's output is not a PNG: ") + e.what() +
                        stderr_tail);
        }
        return bytes;
    }

    /// This process's environment, with PHASESPACE_SHADER_DIR set to the --shader-dir if given
    /// (core::Child passes it to posix_spawn).
    std::vector<std::string> child_environment() const {
        std::vector<std::string> out;
        const std::string key = "PHASESPACE_SHADER_DIR=";
        for (char** e = environ; *e != nullptr; ++e) {
            if (shader_dir_.empty() || !std::string_view(*e).starts_with(key)) out.emplace_back(*e);
        }
        if (!shader_dir_.empty()) out.push_back(key + shader_dir_.string());
        return out;
    }

    figure::SceneRenderer renderer_;
    fs::path shader_dir_;  ///< absolute: the commands run in the manifest's folder
    fs::path dir_;
    std::unique_ptr<TempDir> temp_;
};

struct GoldenCli {
    std::string manifest;
    std::string update = "none";
    std::string report = "output/golden-report";
    std::vector<std::string> filters;
    bool dry_run = false;
    std::vector<std::string> merge_dirs;
    std::string shard, annotations;
    bool json = false;
    std::string baseline_set;
    AssetFlags assets;
    render::Backend backend = render::Backend::auto_;
};

int run_golden(const GoldenCli& o) {
    golden::RunParams params;
    const std::optional<golden::UpdateMode> update = golden::kUpdateModeNames.find(o.update);
    if (!update) {
        usage_error("--update '" + o.update + "' is not one of " +
                    golden::kUpdateModeNames.bar_list());
    }
    params.update = *update;
    const golden::Manifest manifest = golden::load_manifest(o.manifest);
    (void)golden::select_cases(manifest, o.filters);  // a filter that selects nothing: usage error
    CaseImages images(o.backend, render_overrides(o.assets), manifest.dir);
    const char* ci = std::getenv("CI");
    params.ci = ci && *ci;
    params.report_dir = o.report;
    params.filters = o.filters;
    if (!o.baseline_set.empty()) {
        const bool safe =
            o.baseline_set != "." && o.baseline_set != ".." &&
            o.baseline_set.find_first_not_of(
                "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") ==
                std::string::npos;
        if (!safe)
            usage_error("--baseline-set '" + o.baseline_set + "': letters, digits, '.', '_', '-'");
        if (manifest.baselines.empty()) {
            usage_error("--baseline-set: " + o.manifest + " has no 'baselines' folder");
        }
    }
    params.baseline_set = o.baseline_set;
    if (!o.shard.empty()) {
        int i = 0, n = 0;
        char rest = 0;
        if (std::sscanf(o.shard.c_str(), "%d/%d%c", &i, &n, &rest) != 2 || n < 1 || i < 1 ||
            i > n || n > 10000) {
            usage_error("--shard '" + o.shard + "' is not I/N with 1 <= I <= N");
        }
        params.shard_index = i, params.shard_count = n;
    }
    if (!o.annotations.empty() && o.annotations != "github") {
        usage_error("--annotations '" + o.annotations + "' is not one of github");
    }
    const core::StopSignals stop({.restart = true, .second_signal_ends = false});
    g_stop = stop.token();
    params.stop = stop.token();
    params.fingerprint = current_fingerprint(o.backend);
    std::ostringstream quiet;  // --json: the summary replaces the per-case lines
    const golden::RunSummary summary = golden::run_golden(
        manifest, params, [&](const golden::Case& c) { return images(c); },
        o.json ? static_cast<std::ostream&>(quiet) : std::cout);
    if (o.json) std::cout << golden::json_report(manifest, params, summary);
    if (o.annotations == "github") std::cout << golden::github_annotations(manifest, summary);
    std::cout << std::flush;
    return summary.exit_code();
}

/// `golden prune MANIFEST [--dry-run]`: the unused files of the baseline sets, removed.
int run_prune(const GoldenCli& o) {
    const golden::Manifest manifest = golden::load_manifest(o.manifest);
    const golden::PruneResult r = golden::prune_baselines(manifest, o.dry_run);
    for (const std::string& line : r.unused) {
        std::cout << (o.dry_run ? "unused  " : "removed ") << line << "\n";
    }
    std::cout << "golden prune: " << r.unused.size()
              << (o.dry_run ? " unused (nothing removed: --dry-run)" : " removed") << "\n"
              << std::flush;
    return exit_code::ok;
}

/// `golden merge-reports DIR... [--report OUT]`: the shards' reports as one.
int run_merge(const GoldenCli& o) {
    std::vector<fs::path> dirs(o.merge_dirs.begin(), o.merge_dirs.end());
    const golden::MergeSummary m = golden::merge_reports(dirs, o.report);
    std::cout << "golden: " << m.reports << " reports merged: " << m.passed << " passed, "
              << m.failed << " failed, " << m.written << " written, " << m.updated << " updated of "
              << m.cases << " cases";
    if (m.flaky) std::cout << " (" << m.flaky << " flaky)";
    std::cout << "; report " << m.html.string() << "\n" << std::flush;
    return m.exit_code();
}

int parse_and_run(std::vector<std::string> args) {
    CLI::App cli{
        "Golden-image tests: render every case of a manifest and compare it with its baseline "
        "(exact bytes, then the case's tolerance). Exit codes (the table of every phasespace "
        "command): 0 all passed, 1 a case failed, 2 usage error or invalid manifest, 3 manifest "
        "unreadable, 4 baseline, fingerprint or report not writable, 5 environment failure, "
        "130/143 stopped by SIGINT/SIGTERM. See assets/docs/golden.md.",
        "phasespace golden"};
    cli.require_subcommand(1);
    GoldenCli o;
    CLI::App* run = cli.add_subcommand("run", "Run the cases of MANIFEST");
    run->add_option("MANIFEST", o.manifest, "The manifest (TOML)")->required();
    run->add_option("--update", o.update,
                    "Which baselines to write: none, missing, changed (missing and failing) or "
                    "all (missing and differing); with CI set, missing baselines always fail")
        ->capture_default_str();
    run->add_option("--report", o.report,
                    "Folder for report.html, junit.xml and failed cases' actual and diff images")
        ->capture_default_str();
    run->add_option("--filter", o.filters,
                    "Run only cases whose name matches: a glob (five-*) or a substring; "
                    "repeatable")
        ->allow_extra_args(false);
    run->add_option("--baseline-set", o.baseline_set,
                    "With baseline sets: look in this set first and write new baselines into it "
                    "(default: the rendering environment's, as 'phasespace info' gives it)");
    run->add_option("--shard", o.shard,
                    "Run shard I of N (I/N): the selected cases at positions I, I+N, I+2N, ...");
    run->add_flag("--json", o.json,
                  "Print the run's JSON summary instead of the per-case lines (also written as "
                  "report.json in the report folder)");
    run->add_option("--annotations", o.annotations,
                    "github: print GitHub Actions ::error/::warning lines for failed and flaky "
                    "cases");
    add_asset_flags(*run, o.assets);
    add_backend_option(*run, o.backend);
    CLI::App* prune = cli.add_subcommand(
        "prune",
        "Remove the baselines (and hash and fingerprint entries) no case of MANIFEST uses");
    prune->add_option("MANIFEST", o.manifest, "The manifest (TOML), with a 'baselines' folder")
        ->required();
    prune->add_flag("--dry-run", o.dry_run, "Only list them");
    CLI::App* merge = cli.add_subcommand(
        "merge-reports", "Merge the report folders of several runs (shards) into one report");
    merge->add_option("DIR", o.merge_dirs, "Report folders holding report.json")->required();
    merge
        ->add_option("--report", o.report,
                     "Folder for the merged report.html, junit.xml, report.json")
        ->capture_default_str();
    std::reverse(args.begin(), args.end());  // CLI11's vector form takes the arguments reversed
    refuse_meaningless_values(cli);
    try {
        cli.parse(args);
    } catch (const CLI::CallForHelp&) {
        std::cout << (run->parsed()     ? run->help("phasespace golden")
                      : prune->parsed() ? prune->help("phasespace golden")
                      : merge->parsed() ? merge->help("phasespace golden")
                                        : cli.help());
        return exit_code::ok;
    } catch (const CLI::Success&) {
        std::cout << cli.help();
        return exit_code::ok;
    } catch (const CLI::ParseError& e) {
        usage_error(e.what());
    }
    if (merge->parsed()) return run_merge(o);
    return prune->parsed() ? run_prune(o) : run_golden(o);
}

}  // namespace

void add_golden_command(CLI::App& app, int& status) {
    CLI::App* command = app.add_subcommand(
        "golden",
        "Golden-image tests: 'phasespace golden run MANIFEST' renders each case and compares it "
        "with its baseline; see 'phasespace golden --help'");
    command->set_help_flag();
    command->prefix_command();
    command->callback([command, &status] { status = parse_and_run(command->remaining()); });
}

}  // namespace phasespace::app
