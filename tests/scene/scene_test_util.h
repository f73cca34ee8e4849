#pragma once
// Helpers shared by the scene tests.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "scene/scene.h"

namespace phasespace::test {

/// A file under tests/data.
inline std::filesystem::path data_path(std::string_view name) {
    return std::filesystem::path(PHASESPACE_SOURCE_DIR) / "tests" / "data" / name;
}

/// The message parsing `text` (named x.toml) fails with, or "" when it parses; checks that
/// the failure is InvalidInput (exit code 2) with a one-line message.
inline std::string error_of(std::string_view text, const std::vector<std::string>& overrides = {},
                            std::string_view source = "x.toml") {
    try {
        (void)scene::parse_scene(text, source, overrides);
    } catch (const InvalidInput& e) {
        EXPECT_EQ(e.exit_code(), 2);
        const std::string what = e.what();
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        return what;
    }
    return "";
}

/// The same for a file under tests/data.
inline std::string file_error_of(std::string_view name, int code = exit_code::usage) {
    try {
        (void)scene::load_scene(data_path(name));
    } catch (const Error& e) {
        EXPECT_EQ(e.exit_code(), code);
        const std::string what = e.what();
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        return what;
    }
    return "";
}

}  // namespace phasespace::test
