// `phasespace golden run MANIFEST`: the golden-image workflow (assets/docs/golden.md): each
// case's image, made in-process from a scene or by a command, against its baseline.

#include <poll.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <span>
#include <sstream>

#include "animation/animate.h"
#include "animation/streamed_frames.h"
#include "app/commands.h"
#include "app/options.h"
#include "app/render_options.h"
#include "core/bounded_read.h"
#include "core/error.h"
#include "core/format.h"
#include "core/stop.h"
#include "figure/density_stream.h"
#include "figure/render.h"
#include "figure/scene_figure.h"
#include "golden/approve.h"
#include "golden/baselines.h"
#include "golden/command_case.h"
#include "golden/merge.h"
#include "golden/report.h"
#include "golden/run.h"
#include "io/atomic_file.h"
#include "io/png.h"
#include "render/canvas.h"
#include "render/vector.h"
#if PHASESPACE_WITH_SERVER
#include "server/review.h"
#endif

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

/// Makes case images: scenes rendered in-process with one SceneRenderer (with the --font and
/// --shader-dir overrides), commands run in the manifest's folder with {out} (and {phasespace})
/// replaced. A command is the manifest's own command line, so it names its own --font; a
/// --shader-dir reaches it as $PHASESPACE_SHADER_DIR. A PDF or SVG case's file is rasterised
/// into the PNG compared (pdftocairo, rsvg-convert at the case's dpi).
class CaseImages {
  public:
    /// Loads the --font now: one that cannot be read is the run's error, not every case's.
    CaseImages(render::Backend backend, const figure::RenderOverrides& overrides,
               const fs::path& manifest_dir, std::vector<std::string> budget_sets)
        : renderer_(backend, overrides),
          budget_sets_(std::move(budget_sets)),
          commands_(manifest_dir, overrides.shader_dir) {}

    golden::MadeImage operator()(const golden::Case& c) {
        golden::MadeImage made;
        if (c.kind == golden::CaseKind::scene) {
            made.bytes = scene_image(c);
        } else {
            io::Image pixels;
            made.bytes = commands_.image(c, g_stop, &pixels);
            if (pixels.width() > 0) made.pixels = std::move(pixels);  // a PNG the command wrote
        }
        return made;
    }

    /// A frames case's frames: a scene's animation rendered in-process (only the selected
    /// frames, each as `frame = K` renders it), or what its command writes.
    std::int64_t frames(const golden::Case& c, const golden::FrameSink& sink) {
        if (c.kind == golden::CaseKind::command) return commands_.frames(c, sink, g_stop);
        std::vector<std::string> sets = c.sets;
        sets.insert(sets.end(), budget_sets_.begin(), budget_sets_.end());
        const scene::Scene s = animation::animation_scene(scene::load_scene(c.scene, sets));
        const animation::FramePlan plan = animation::plan_frames(s);
        if (figure::density_streams(s)) {  // stepped from frame to frame, as animate does
            animation::StreamedFrames streamed(s, streamed_options());
            io::Image image;
            for (const std::int64_t k : c.frames->indices(plan.frames)) {
                g_stop.throw_if_requested("the report was not written");
                streamed.render(renderer_, k - 1, image);
                sink(k, image);
            }
            return plan.frames;
        }
        const std::vector<sim::BatchRun> runs = figure::simulate_scene(s, true);
        for (const std::int64_t k : c.frames->indices(plan.frames)) {
            g_stop.throw_if_requested("the report was not written");
            sink(k, renderer_.render(s, figure::runs_until(s, runs, plan.time(k - 1))));
        }
        return plan.frames;
    }

  private:
    std::vector<std::byte> scene_image(const golden::Case& c) {
        std::vector<std::string> sets = c.sets;
        sets.insert(sets.end(), budget_sets_.begin(), budget_sets_.end());
        if (!c.frame && c.output != golden::Output::png) {
            const scene::Scene s = scene::load_scene(c.scene, sets);
            const scene::Format format =
                c.output == golden::Output::pdf ? scene::Format::pdf : scene::Format::svg;
            render::VectorDocument document(figure::vector_params(format));
            renderer_.render_page(s, document, streamed_options());  // streamed or recorded
            const std::string bytes = document.finish();
            const fs::path file = commands_.scratch(
                c.name + "." + std::string(golden::kOutputNames.name_of(c.output)));
            io::write_file_atomic(file,
                                  std::as_bytes(std::span<const char>(bytes.data(), bytes.size())));
            std::vector<std::byte> png = commands_.rasterise(c, file, g_stop);
            std::error_code ec;
            fs::remove(file, ec);
            return png;
        }
        if (!c.frame)
            return io::encode_png(
                renderer_.render(scene::load_scene(c.scene, sets), streamed_options()));
        const scene::Scene s = animation::animation_scene(scene::load_scene(c.scene, sets));
        const animation::FramePlan plan = animation::plan_frames(s);
        if (*c.frame > plan.frames) {
            throw InvalidInput(c.where + ": frame " + std::to_string(*c.frame) + ": " +
                               c.scene.string() + " has " + std::to_string(plan.frames) +
                               " frames");
        }
        if (figure::density_streams(s)) {
            animation::StreamedFrames streamed(s, streamed_options());
            io::Image image;
            streamed.render(renderer_, *c.frame - 1, image);
            return io::encode_png(image);
        }
        const std::vector<sim::BatchRun> runs = figure::simulate_scene(s, true);
        return io::encode_png(
            renderer_.render(s, figure::runs_until(s, runs, plan.time(*c.frame - 1))));
    }

    /// How a streamed case steps: stopped by the run's signals between tiles of springs.
    static figure::StreamOptions streamed_options() {
        figure::StreamOptions o;
        o.stop = g_stop;
        o.undone = "the report was not written";
        return o;
    }

    figure::SceneRenderer renderer_;
    std::vector<std::string> budget_sets_;  ///< --budget, as sim.*_budget overrides
    golden::CommandCases commands_;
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
    std::vector<std::string> approve_cases;  ///< approve: REPORT_OR_MANIFEST then the cases
    bool all_failed = false;
    int port = 0;
    int jobs = 0;  ///< --jobs: command cases made at once (0: the hardware threads)
    AssetFlags assets;
    std::vector<std::string> budgets;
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
    std::vector<std::string> budget_sets;
    append_budget_overrides(o.budgets, budget_sets);
    CaseImages images(o.backend, render_overrides(o.assets), manifest.dir, budget_sets);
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
    params.jobs = o.jobs;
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
    const core::StopSignals stop({.restart = true, .second_signal_ends = true});
    g_stop = stop.token();
    params.stop = stop.token();
    params.fingerprint = current_fingerprint(o.backend);
    params.make_frames = [&](const golden::Case& c, const golden::FrameSink& sink) {
        return images.frames(c, sink);
    };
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

/// `golden approve REPORT_OR_MANIFEST CASE...|--all-failed`: kept actual images as baselines.
int run_approve(const GoldenCli& o) {
    if (o.approve_cases.empty()) usage_error("golden approve: REPORT_OR_MANIFEST is required");
    const fs::path given = o.approve_cases.front();
    const std::vector<std::string> names(o.approve_cases.begin() + 1, o.approve_cases.end());
    if (names.empty() == !o.all_failed) {
        usage_error(o.all_failed ? "golden approve: --all-failed and case names exclude each other"
                                 : "golden approve: name the cases to approve, or --all-failed");
    }
    std::error_code ec;
    const bool is_report = fs::is_directory(given, ec);
    golden::ApproveParams p;
    p.report_dir = is_report ? given : fs::path(o.report);
    p.cases = names;
    p.all_failed = o.all_failed;
    const golden::Manifest manifest =
        golden::load_manifest(is_report ? golden::report_manifest(given) : given);
    const std::vector<golden::Approved> done = golden::approve_baselines(manifest, p);
    for (const golden::Approved& a : done) {
        std::cout << "APPROVED " << a.name << ":";
        for (const fs::path& f : a.written) std::cout << " " << f.string();
        std::cout << "\n";
    }
    std::cout << "golden approve: " << done.size() << " baseline(s) written\n" << std::flush;
    return exit_code::ok;
}

/// `golden review MANIFEST`: the run, then its report served with approve buttons until
/// SIGINT or SIGTERM.
#if PHASESPACE_WITH_SERVER
int run_review(GoldenCli o) {
    if (o.port < 0 || o.port > 65535) usage_error("--port: expected 0 ... 65535");
    const int run_status = run_golden(o);
    server::ReviewOptions r;
    r.port = o.port;
    r.manifest = golden::load_manifest(o.manifest);
    r.report_dir = o.report;
    core::StopSignals stop({.restart = true, .second_signal_ends = true});
    server::ReviewServer server(std::move(r));
    std::cout << server.url() << std::endl;
    pollfd fd{stop.wake_fd(), POLLIN, 0};
    while (stop.signal() == 0) {
        if (::poll(&fd, 1, 1000) < 0 && errno != EINTR) break;
    }
    server.stop();
    std::cerr << "phasespace golden review: stopped by " << core::signal_name(stop.signal()) << " ("
              << server.approved() << " approved; the run "
              << (run_status == 0 ? "passed" : "had failures") << ")\n";
    return exit_code::ok;
}
#else
/// The phasespace executable hands `golden review` to phasespace-serve before parsing
/// (app/server_binary.h), so this is not reached.
int run_review(const GoldenCli&) {
    throw Error("golden review runs in phasespace-serve (app/server_binary.h)");
}
#endif

int parse_and_run(std::vector<std::string> args) {
    CLI::App cli{
        "Golden-image tests: render every case of a manifest and compare it with its baseline "
        "(exact bytes, then the case's tolerance). Exit codes (the table of every phasespace "
        "command): 0 all passed, 1 a case failed, 2 usage error or invalid manifest, 3 manifest "
        "unreadable, 4 baseline, fingerprint or report not writable, 5 environment failure, "
        "130/143 stopped by SIGINT/SIGTERM; approve: 0 written, 2 refused (an unknown, passing or "
        "stale case), 3 no readable report.json; review: 0 when stopped. A case with frames = "
        "\"all\" (or 1-based FIRST:LAST[:STEP] ranges) checks an animation frame by frame: a "
        "scene's, or the GIF, MP4 (through ffmpeg) or PNG-frame folder its command writes, "
        "against per-frame pixel hashes (NAME.frames.sha256) and keyframe images. See "
        "assets/docs/golden.md.",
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
    run->add_option("-j,--jobs", o.jobs,
                    "Command cases made at once (their commands run and PNGs decoded ahead on "
                    "other threads; 0: the hardware threads, 1: one at a time); the output keeps "
                    "the manifest's order")
        ->check(CLI::Range(0, 256))
        ->capture_default_str();
    add_asset_flags(*run, o.assets);
    add_budget_option(*run, o.budgets);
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
    CLI::App* approve = cli.add_subcommand(
        "approve",
        "Write the actual images a report kept as the new baselines (into the set the run "
        "wrote to), with their fingerprints; refuses unknown or passing cases and a report "
        "older than a baseline it would replace");
    approve
        ->add_option("REPORT_OR_MANIFEST CASE", o.approve_cases,
                     "A report folder (holding report.json), or the manifest with --report; then "
                     "the case names")
        ->required();
    approve->add_flag("--all-failed", o.all_failed, "Every failed case with a kept image");
    approve->add_option("--report", o.report, "The report folder when a manifest is given")
        ->capture_default_str();
    CLI::App* review = cli.add_subcommand(
        "review",
        "Run MANIFEST, then serve its report on 127.0.0.1 with a token and approve buttons "
        "(POST /api/approve) until SIGINT/SIGTERM (exit 0)");
    review->add_option("MANIFEST", o.manifest, "The manifest (TOML)")->required();
    review->add_option("--report", o.report, "Folder for the report")->capture_default_str();
    review->add_option("--filter", o.filters, "As for golden run")->allow_extra_args(false);
    review->add_option("--baseline-set", o.baseline_set, "As for golden run");
    review->add_option("--port", o.port, "Port (0: any free one, printed in the URL)")
        ->capture_default_str();
    add_asset_flags(*review, o.assets);
    add_backend_option(*review, o.backend);
    std::reverse(args.begin(), args.end());  // CLI11's vector form takes the arguments reversed
    refuse_meaningless_values(cli);
    try {
        cli.parse(args);
    } catch (const CLI::CallForHelp&) {
        std::cout << (run->parsed()       ? run->help("phasespace golden")
                      : prune->parsed()   ? prune->help("phasespace golden")
                      : merge->parsed()   ? merge->help("phasespace golden")
                      : approve->parsed() ? approve->help("phasespace golden")
                      : review->parsed()  ? review->help("phasespace golden")
                                          : cli.help());
        return exit_code::ok;
    } catch (const CLI::Success&) {
        std::cout << cli.help();
        return exit_code::ok;
    } catch (const CLI::ParseError& e) {
        usage_error(e.what());
    }
    if (merge->parsed()) return run_merge(o);
    if (approve->parsed()) return run_approve(o);
    if (review->parsed()) return run_review(o);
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
