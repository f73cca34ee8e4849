#pragma once
// The toml layer owns what scene files and golden manifests share about TOML: toml++ behind one
// include (include.h), this lexical guard in front of its parser, and literals for writing
// (text.h). It may use only core.
//
// A lexical pre-check of scene text for what the TOML parser must not see. Debian 12's toml++
// 3.3.0 reaches __builtin_unreachable (undefined behaviour) when it asks whether a non-ASCII
// character in U+00A1-U+0499, U+2BCE-U+2FC7 or U+FB06-U+FEFE is whitespace
// (marzer/tomlplusplus#190, #295; fixed upstream after 3.3). It asks that of every character
// outside strings and comments and of the character after a backslash in a multi-line basic
// string; TOML allows no non-ASCII character outside strings and comments anyway.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace phasespace::tomlio {

struct TomlHazard {
    std::size_t line = 1, column = 1;  ///< 1-based; the column counts characters (code points)
    std::string what;                  ///< one line, e.g. "unexpected character U+00DF ..."
};

/// The first non-ASCII character of `text` outside strings and comments, or right after a
/// backslash (or a line-ending backslash and its whitespace) in a multi-line basic string;
/// nullopt when there is none. Only the text before the first invalid UTF-8 sequence is looked
/// at (toml++ refuses that sequence safely, with its own message); text that is not TOML for
/// other reasons is left to the parser too.
std::optional<TomlHazard> find_toml_hazard(std::string_view text);

}  // namespace phasespace::tomlio
