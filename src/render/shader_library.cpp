#include "render/shader_library.h"
#include "core/bounded_read.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "embedded/shaders.h"

namespace phasespace::render {

ShaderLibrary::ShaderLibrary(std::filesystem::path dir) : dir_(std::move(dir)) {
    if (dir_.empty()) {
        if (const char* env = std::getenv("PHASESPACE_SHADER_DIR"); env != nullptr) dir_ = env;
    }
}

std::string ShaderLibrary::source(std::string_view file_name) const {
    if (dir_.empty()) {
        const auto bytes = embedded::shaders(file_name);
        if (bytes.empty()) throw Error("no embedded shader " + std::string(file_name));
        return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
    }
    const std::filesystem::path path = dir_ / std::string(file_name);
    return read_bounded(path, InputKind::shader);
}

std::string ShaderLibrary::origin(std::string_view file_name) const {
    if (dir_.empty()) return "embedded " + std::string(file_name);
    return (dir_ / std::string(file_name)).string();
}

}  // namespace phasespace::render
