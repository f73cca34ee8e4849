#pragma once
// A command case's image: the manifest's own command line run as a child process in the
// manifest's folder, with {out} a private temporary file and {phasespace} this executable; and
// the rasterising of a case's PDF or SVG into the PNG compared.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/stop.h"
#include "golden/manifest.h"
#include "golden/run.h"
#include "io/temp_dir.h"

namespace phasespace::golden {

/// Runs command cases. Each runs in its own process group (a timeout or a stop ends the whole
/// tree), stdin from /dev/null, stdout and stderr into a log of which the failure message
/// quotes the last lines; the environment is this process's, with PHASESPACE_SHADER_DIR set to
/// `shader_dir` when it is given (a command names its own --font). image() and frames() may be
/// called from several threads at once (golden run --jobs), for cases of different names.
class CommandCases {
  public:
    CommandCases(std::filesystem::path manifest_dir, std::filesystem::path shader_dir);
    ~CommandCases();
    CommandCases(const CommandCases&) = delete;
    CommandCases& operator=(const CommandCases&) = delete;

    /// The bytes case `c`'s command wrote at {out}: a PNG, or a GIF for an animation case,
    /// checked to decode; a PDF or SVG (`output`) rasterised into a PNG. Throws Error saying what
    /// went wrong (exit status, signal, timeout, no file, not an image) with the command's last 8
    /// lines of output; core::Interrupted when `stop` asks to stop (the command is then ended).
    /// `pixels` (when given) gets a PNG's decoded pixels, decoded to check them anyway.
    std::vector<std::byte> image(const Case& c, const core::StopToken& stop,
                                 io::Image* pixels = nullptr);

    /// A frames case's command run with {out} a GIF, an MP4 or an empty folder (the case's
    /// `output`), then its frames given to `sink` one by one (a video's through ffmpeg, one in
    /// memory at a time); returns the frame count. Throws as image() does.
    std::int64_t frames(const Case& c, const FrameSink& sink, const core::StopToken& stop);

    /// The PNG of case `c`'s PDF or SVG file `in` at the case's dpi: pdftocairo (poppler-utils)
    /// or rsvg-convert (librsvg2-bin), run as a command is (its timeout, the stop token).
    std::vector<std::byte> rasterise(const Case& c, const std::filesystem::path& in,
                                     const core::StopToken& stop);

    /// A path named `name` in the private temporary folder (made at its first use).
    std::filesystem::path scratch(const std::string& name);

  private:
    /// Runs case `c`'s command with {out} = `out`; returns the tail of its output for messages.
    /// Throws Error when it fails (exit status, signal, timeout), Interrupted when stopped.
    std::string run_command(const Case& c, const std::filesystem::path& out,
                            const core::StopToken& stop);
    std::vector<std::string> child_environment() const;

    std::filesystem::path dir_;
    std::filesystem::path shader_dir_;   ///< absolute: the commands run in the manifest's folder
    std::unique_ptr<io::TempDir> temp_;  ///< made at the first command case
    std::mutex temp_mutex_;              ///< guards temp_'s making
};

}  // namespace phasespace::golden
