#include "golden/command_case.h"

#include <stdlib.h>
#include <unistd.h>

#include <string_view>
#include <system_error>

#include "core/bounded_read.h"
#include "core/error.h"
#include "core/format.h"
#include "core/process.h"
#include "io/gif_read.h"
#include "io/png.h"
#include "io/temp_dir.h"
#include "io/video_read.h"

extern char** environ;

namespace phasespace::golden {
namespace fs = std::filesystem;

namespace {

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

/// The last `lines` non-empty lines of the last 64 KiB of a command's log (a command may print
/// gigabytes, the report needs lines), each on its own "  stderr: " line.
std::string log_tail(const fs::path& log, std::size_t lines) {
    std::string out;
    for (const std::string& line : io::last_lines(log, lines)) out += "\n  stderr: " + line;
    return out;
}

}  // namespace

CommandCases::CommandCases(fs::path manifest_dir, fs::path shader_dir)
    : dir_(manifest_dir.empty() ? fs::path(".") : std::move(manifest_dir)),
      shader_dir_(shader_dir.empty() ? fs::path() : fs::absolute(shader_dir)) {}

CommandCases::~CommandCases() = default;

fs::path CommandCases::scratch(const std::string& name) {
    const std::lock_guard lock(temp_mutex_);
    if (!temp_) temp_ = std::make_unique<io::TempDir>("phasespace-golden");
    return temp_->path() / name;
}

std::string CommandCases::run_command(const Case& c, const fs::path& out,
                                      const core::StopToken& stop) {
    const fs::path log = scratch(c.name + ".stderr");
    std::error_code ec;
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
    core::SpawnOptions spawn;
    spawn.argv = argv;
    spawn.working_dir = dir_.string();
    spawn.stdout_path = log.string();
    spawn.stderr_to_stdout = true;
    spawn.own_process_group = true;
    spawn.environment = child_environment();
    core::Child child(spawn);
    const core::ChildExit exit = child.wait(c.timeout, stop);
    if (exit.how == core::ChildExit::How::stopped) {
        fs::remove_all(out, ec);
        throw core::Interrupted(stop.signal(), "the report was not written");
    }
    const std::string stderr_tail = log_tail(log, 8);
    if (exit.how == core::ChildExit::How::timed_out) {
        throw Error("the command timed out after " + format_number(c.timeout) +
                    " s and was killed" + stderr_tail);
    }
    if (exit.how == core::ChildExit::How::signaled) {
        throw Error("the command was killed by signal " + std::to_string(exit.code) + stderr_tail);
    }
    if (exit.code != 0) {
        throw Error("the command exited with status " + std::to_string(exit.code) + stderr_tail);
    }
    return stderr_tail;
}

std::vector<std::byte> CommandCases::image(const Case& c, const core::StopToken& stop,
                                           io::Image* pixels) {
    // {out} ends in the extension of what the command is to write, for tools that go by it: an
    // animation case's GIF, or the case's output (png, pdf, svg)
    const fs::path out = scratch(
        c.name + (c.animation() ? std::string(".gif")
                                : std::string(".") + std::string(kOutputNames.name_of(c.output))));
    std::error_code ec;
    fs::remove(out, ec);
    const std::string stderr_tail = run_command(c, out, stop);
    if (!fs::is_regular_file(out)) {
        throw Error("the command exited with status 0 but wrote no file at {out}" + stderr_tail);
    }
    if (c.output != Output::png) {
        std::vector<std::byte> png = rasterise(c, out, stop);
        fs::remove(out, ec);
        return png;
    }
    std::vector<std::byte> bytes;
    try {
        if (c.animation()) {
            bytes = io::read_gif_bytes(out);
            fs::remove(out, ec);
            (void)io::decode_gif(bytes, "{out}");
        } else {
            bytes = io::read_png_bytes(out, "{out}");
            fs::remove(out, ec);
            io::Image decoded = io::decode_png(bytes, "{out}");
            if (pixels != nullptr) *pixels = std::move(decoded);
        }
    } catch (const Error& e) {
        fs::remove(out, ec);
        throw Error(std::string("the command's output is not a ") +
                    (c.animation() ? "GIF: " : "PNG: ") + e.what() + stderr_tail);
    }
    return bytes;
}

std::int64_t CommandCases::frames(const Case& c, const FrameSink& sink,
                                  const core::StopToken& stop) {
    // {out}: NAME.gif, NAME.mp4, or an empty folder NAME.frames for PNG frames
    const fs::path out = scratch(c.name + (c.frames_from == FramesFrom::gif   ? ".gif"
                                           : c.frames_from == FramesFrom::mp4 ? ".mp4"
                                                                              : ".frames"));
    std::error_code ec;
    fs::remove_all(out, ec);
    if (c.frames_from == FramesFrom::folder) fs::create_directories(out, ec);
    const std::string stderr_tail = run_command(c, out, stop);
    // the output goes when this returns, whatever happens
    struct Remove {
        fs::path path;
        ~Remove() {
            std::error_code e;
            fs::remove_all(path, e);
        }
    } remove{out};
    const bool folder = c.frames_from == FramesFrom::folder;
    if (folder ? !fs::is_directory(out, ec) : !fs::is_regular_file(out, ec)) {
        throw Error(std::string("the command exited with status 0 but wrote no ") +
                    (folder ? "folder" : "file") + " at {out}" + stderr_tail);
    }
    try {
        return io::read_animation(
            out, c.frames_from == FramesFrom::mp4 ? "mp4" : "",
            [&](std::int64_t k, const io::Image& frame) { sink(k, frame); }, stop);
    } catch (const core::Interrupted&) {
        throw;
    } catch (const Error& e) {
        throw Error(std::string("the command's output is not ") +
                    (folder                             ? "a folder of PNG frames: "
                     : c.frames_from == FramesFrom::gif ? "a GIF: "
                                                        : "a readable video: ") +
                    e.what() + stderr_tail);
    }
}

std::vector<std::byte> CommandCases::rasterise(const Case& c, const fs::path& in,
                                               const core::StopToken& stop) {
    const fs::path out = scratch(c.name + ".raster.png");
    const fs::path log = scratch(c.name + ".raster.stderr");
    std::error_code ec;
    fs::remove(out, ec);
    const std::string dpi = format_number(c.dpi);
    core::SpawnOptions spawn;
    if (c.output == Output::pdf) {
        // pdftocairo appends ".png" to the name it is given
        const fs::path stem = out.parent_path() / out.stem();
        spawn.argv = {"pdftocairo", "-png", "-singlefile", "-r", dpi, in.string(), stem.string()};
    } else {
        spawn.argv = {"rsvg-convert", "--dpi-x", dpi,        "--dpi-y",    dpi,
                      "--format",     "png",     "--output", out.string(), in.string()};
    }
    spawn.stdout_path = log.string();
    spawn.stderr_to_stdout = true;
    spawn.own_process_group = true;
    const std::string tool = spawn.argv[0];
    core::Child child(spawn);
    const core::ChildExit exit = child.wait(c.timeout, stop);
    if (exit.how == core::ChildExit::How::stopped)
        throw core::Interrupted(stop.signal(), "the report was not written");
    if (exit.how != core::ChildExit::How::exited || exit.code != 0 || !fs::is_regular_file(out))
        throw Error(tool + " could not rasterise the " +
                    std::string(kOutputNames.name_of(c.output)) + " (" + exit.describe() + ")" +
                    log_tail(log, 8));
    std::vector<std::byte> bytes = io::read_png_bytes(out, tool + "'s PNG");
    fs::remove(out, ec);
    return bytes;
}

std::vector<std::string> CommandCases::child_environment() const {
    std::vector<std::string> out;
    const std::string key = "PHASESPACE_SHADER_DIR=";
    for (char** e = environ; *e != nullptr; ++e) {
        if (shader_dir_.empty() || !std::string_view(*e).starts_with(key)) out.emplace_back(*e);
    }
    if (!shader_dir_.empty()) out.push_back(key + shader_dir_.string());
    return out;
}

}  // namespace phasespace::golden
