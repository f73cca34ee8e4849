// Stopping `render` on SIGINT/SIGTERM, and `render --watch`.
#include "app/render_watch.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <utility>

#include "core/message.h"
#include "figure/density_stream.h"
#include "figure/scene_figure.h"
#include "io/atomic_file.h"
#include "io/png.h"
#include "render/shader_library.h"
#include "render/vector.h"

namespace phasespace::app {

std::filesystem::path render_scene_file(figure::SceneRenderer& renderer, const scene::Scene& s,
                                        const std::filesystem::path& output, bool single,
                                        const StopSignals& stop,
                                        std::optional<scene::Format> format) {
    const std::filesystem::path dest = figure::output_path(s, output, single, format);
    const scene::Format f = figure::output_format(s, dest, format);
    const std::string not_written = dest.string() + " was not written";
    stop.check(not_written);
    // a scene of density panels only streams its runs: no trajectory (figure/density_stream.h)
    const bool streams = figure::density_streams(s);
    std::vector<sim::BatchRun> runs;
    if (!streams) runs = figure::simulate_scene(s, false, stop.token());
    stop.check(not_written);
    figure::StreamOptions streamed;  // stopped between tiles of springs
    streamed.stop = stop.token();
    streamed.undone = not_written;
    if (f != scene::Format::png) {
        render::VectorDocument document(figure::vector_params(f));
        if (streams)
            renderer.render_page(s, document, streamed);
        else
            renderer.render_page(s, runs, document);
        const std::string bytes = document.finish();
        stop.check(not_written);
        io::write_file_atomic(dest, std::as_bytes(std::span(bytes.data(), bytes.size())));
        return dest;
    }
    const io::Image image = streams ? renderer.render(s, streamed) : renderer.render(s, runs);
    stop.check(not_written);
    io::write_png(dest, image);
    return dest;
}

namespace {

/// "14:03:27": the local time, for the lines of a watch.
std::string clock_text() {
    const std::time_t now = std::time(nullptr);
    std::tm local{};
    localtime_r(&now, &local);
    char text[16];
    std::strftime(text, sizeof text, "%H:%M:%S", &local);
    return text;
}

bool is_shader_file(const std::string& name) {
    const std::string ext = std::filesystem::path(name).extension().string();
    for (const char* e : {".vert", ".frag", ".geom", ".comp", ".tesc", ".tese", ".glsl"}) {
        if (ext == e) return true;
    }
    return false;
}

/// What a changed file means: a scene to render again, or the font / shaders.
struct Target {
    std::string name;   ///< file name in the folder; empty = any shader file
    std::size_t scene;  ///< index into the scenes, or kAssets
};
constexpr std::size_t kAssets = static_cast<std::size_t>(-1);

/// inotify watches on the folders of the watched files, filtered by name.
class FolderWatch {
  public:
    FolderWatch() : fd_(::inotify_init1(IN_NONBLOCK | IN_CLOEXEC)) {
        if (fd_ < 0)
            throw Error(std::string("cannot watch files (inotify): ") + std::strerror(errno));
    }
    ~FolderWatch() { ::close(fd_); }
    FolderWatch(const FolderWatch&) = delete;
    FolderWatch& operator=(const FolderWatch&) = delete;

    int fd() const { return fd_; }

    void add(const std::filesystem::path& folder, Target target) {
        const std::filesystem::path dir = folder.empty() ? "." : folder;
        // IN_CLOSE_WRITE: written in place; IN_MOVED_TO: replaced by a rename (vim, emacs, VS
        // Code); IN_CREATE: deleted and made anew; *_SELF: the folder itself went away
        const int wd = ::inotify_add_watch(
            fd_, dir.c_str(),
            IN_CLOSE_WRITE | IN_MOVED_TO | IN_CREATE | IN_DELETE_SELF | IN_MOVE_SELF | IN_ONLYDIR);
        if (wd < 0) {
            throw Error("cannot watch the folder '" + dir.string() + "': " + std::strerror(errno));
        }
        folders_[wd].path = dir;
        folders_[wd].targets.push_back(std::move(target));
    }

    /// Reads the pending events; adds the scenes they touch to `scenes` (kAssets for the font
    /// or a shader). Returns whether any event touched a watched file; throws Error when a
    /// watched folder was removed or moved.
    bool read(std::set<std::size_t>& scenes) {
        alignas(inotify_event) char buffer[16384];
        bool touched = false;
        while (true) {
            const ssize_t n = ::read(fd_, buffer, sizeof buffer);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) break;
            for (ssize_t at = 0; at < n;) {
                const auto* e = reinterpret_cast<const inotify_event*>(buffer + at);
                at += static_cast<ssize_t>(sizeof(inotify_event) + e->len);
                if (e->mask & IN_Q_OVERFLOW) {  // events were lost: assume everything changed
                    for (const auto& [wd, f] : folders_)
                        for (const Target& t : f.targets) scenes.insert(t.scene);
                    touched = true;
                    continue;
                }
                const auto folder = folders_.find(e->wd);
                if (folder == folders_.end()) continue;
                if (e->mask & (IN_DELETE_SELF | IN_MOVE_SELF | IN_IGNORED)) {
                    throw ReadError("the folder '" + folder->second.path.string() +
                                    "' was removed or moved; stopped watching");
                }
                const std::string name = e->len > 0 ? std::string(e->name) : std::string();
                for (const Target& t : folder->second.targets) {
                    if (t.name == name || (t.name.empty() && is_shader_file(name))) {
                        scenes.insert(t.scene);
                        touched = true;
                    }
                }
            }
        }
        return touched;
    }

  private:
    struct Folder {
        std::filesystem::path path;
        std::vector<Target> targets;
    };
    int fd_;
    std::map<int, Folder> folders_;
};

/// Waits for one of `fds` to be readable or `timeout_ms` (-1 = forever); returns the revents.
std::vector<short> wait_for(std::initializer_list<int> fds, int timeout_ms) {
    std::vector<pollfd> p;
    for (const int fd : fds) p.push_back({fd, POLLIN, 0});
    while (::poll(p.data(), p.size(), timeout_ms) < 0) {
        if (errno != EINTR) throw Error(std::string("poll: ") + std::strerror(errno));
        // a signal: the wake pipe is readable now
    }
    std::vector<short> out;
    for (const pollfd& q : p) out.push_back(q.revents);
    return out;
}

}  // namespace

int watch_scenes(const WatchParams& params, figure::SceneRenderer& renderer,
                 const StopSignals& stop) {
    FolderWatch watch;
    for (std::size_t i = 0; i < params.scenes.size(); ++i) {
        watch.add(params.scenes[i].parent_path(), {params.scenes[i].filename().string(), i});
    }
    if (!params.overrides.font.empty()) {
        watch.add(params.overrides.font.parent_path(),
                  {params.overrides.font.filename().string(), kAssets});
    }
    const std::filesystem::path shader_dir =
        render::ShaderLibrary(params.overrides.shader_dir).dir();
    if (!shader_dir.empty()) watch.add(shader_dir, {"", kAssets});

    const bool single = params.scenes.size() == 1;
    const auto error_line = [&](const std::string& what) {
        std::cerr << "phasespace: " << clock_text()
                  << " error: " << core::bounded_line(params.message(what)) << std::endl;
    };
    // Renders the scenes in `which` (kAssets: re-read the font and shaders, then all scenes).
    const auto render = [&](std::set<std::size_t> which) {
        if (which.count(kAssets)) {
            which.clear();
            for (std::size_t i = 0; i < params.scenes.size(); ++i) which.insert(i);
            try {
                renderer.reload();
            } catch (const Error& e) {
                error_line(e.what());
                return;
            }
        }
        for (const std::size_t i : which) {
            stop.check("stopped watching");
            const auto start = std::chrono::steady_clock::now();
            try {
                const scene::Scene s = scene::load_scene(params.scenes[i], params.sets);
                const std::filesystem::path dest =
                    render_scene_file(renderer, s, params.output, single, stop, params.format);
                const double ms = std::chrono::duration<double, std::milli>(
                                      std::chrono::steady_clock::now() - start)
                                      .count();
                std::cout << "phasespace: " << clock_text() << " rendered "
                          << params.scenes[i].string() << " -> " << dest.string() << " in "
                          << static_cast<long long>(ms) << " ms" << std::endl;
            } catch (const Interrupted&) {
                throw;
            } catch (const std::exception& e) {
                error_line(e.what());
            }
        }
    };

    std::cerr << "phasespace: watching " << params.scenes.size() << (single ? " scene" : " scenes")
              << " (Ctrl-C to stop)" << std::endl;
    try {
        std::set<std::size_t> all;
        for (std::size_t i = 0; i < params.scenes.size(); ++i) all.insert(i);
        render(all);
        while (true) {
            std::set<std::size_t> changed;
            auto ready = wait_for({watch.fd(), stop.wake_fd()}, -1);
            stop.check("stopped watching");
            if (!watch.read(changed)) continue;
            // settle: wait until the burst of events of one save is over
            const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
            while (std::chrono::steady_clock::now() < deadline) {
                ready =
                    wait_for({watch.fd(), stop.wake_fd()}, static_cast<int>(params.settle.count()));
                stop.check("stopped watching");
                if (!(ready[0] & POLLIN)) break;
                watch.read(changed);
            }
            render(std::move(changed));
        }
    } catch (const Interrupted&) {
        std::cerr << "phasespace: " << clock_text() << " stopped watching ("
                  << core::signal_name(stop.signal()) << ")" << std::endl;
        return exit_code::ok;
    }
}

}  // namespace phasespace::app
