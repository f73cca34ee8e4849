#pragma once
// Where shader sources come from: the files embedded in the binary, or a directory on disk
// (RenderParams::shader_dir or the PHASESPACE_SHADER_DIR environment variable) that overrides
// them for shader development.

#include <filesystem>
#include <string>
#include <string_view>

namespace phasespace::render {

class ShaderLibrary {
  public:
    /// Sources from `dir` if it is not empty, else from $PHASESPACE_SHADER_DIR if set and not
    /// empty, else the embedded copies.
    explicit ShaderLibrary(std::filesystem::path dir = {});

    /// The text of the shader file `file_name` ("polyline.vert"); throws ReadError (exit code
    /// 3) naming the path if the override directory lacks it.
    std::string source(std::string_view file_name) const;
    /// What `source(file_name)` reads: the file's path, or "embedded <file_name>".
    std::string origin(std::string_view file_name) const;
    /// The override directory, empty for the embedded sources.
    const std::filesystem::path& dir() const { return dir_; }

  private:
    std::filesystem::path dir_;
};

}  // namespace phasespace::render
