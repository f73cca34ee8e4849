#pragma once
// The properties the fuzz targets check, one function per target. Each returns normally when the
// input was handled as documented (accepted, or refused with the documented error) and throws
// PropertyViolation otherwise; any other exception escaping is a bug as well. The libFuzzer
// targets call them, and so does the regression test that replays tests/data/fuzz-regressions.

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace phasespace::fuzz {

/// The code under test broke its documented contract (a wrong result, not an error message).
class PropertyViolation : public std::logic_error {
  public:
    using std::logic_error::logic_error;
};

/// The name scene texts are parsed under, as if the CLI had read a file of that name.
inline constexpr std::string_view scene_file_name = "fuzz.toml";

/// Scene parser: `parse_scene(text, "fuzz.toml")` (what `load_scene` does with the file's bytes)
/// returns a Scene or throws InvalidInput with a one-line message naming "fuzz.toml"; a returned
/// Scene writes back (`to_toml`) as TOML that parses to the same Scene.
void check_scene_text(std::string_view text);

/// `--set` parser: every line of `text` (ending at '\n' or at the end) is one override (as `--set
/// LINE` on the command line) applied to tests/data/scenes/full.toml, the scene with every key;
/// same contract as above, with errors naming "--set ..." or the scene file.
void check_overrides(std::string_view text);

/// PNG reader: `decode_png` (what `read_png`, used by compare, does with the file's bytes)
/// returns a non-empty RGBA8 image or throws UnreadableImage whose message names the file; the
/// same holds for the bytes with every chunk CRC recomputed (so the mutated contents get past
/// the CRC check); a decoded image of up to 1 Mpx encodes and decodes back to itself.
void check_png(std::span<const std::byte> bytes);

/// The name manifest texts are parsed under.
inline constexpr std::string_view manifest_file_name = "fuzz-manifest.toml";

/// Golden manifest parser: `parse_manifest(text, "fuzz-manifest.toml")` (what `load_manifest`
/// does with the file's bytes) returns a Manifest whose cases have unique, non-empty names, a
/// baseline, and a scene or a command (not both), or throws InvalidInput with one line naming
/// the file.
void check_manifest(std::string_view text);

/// The interactive session's command language: every line of `text` is parsed as a command
/// line (`parse_command`) and as a JSON request (`parse_json_command`); each returns a command
/// or throws InvalidInput with one line; a parsed line gives back its own words (a command's
/// name is its first word, its text the trimmed line), and a JSON request's name is one of
/// command_names().
void check_commands(std::string_view text);

/// Force-law expressions: ForceLaw::make(text, {"a", "b"}) (what [model] force and --force do)
/// returns a law or throws InvalidInput whose ExpressionError column lies in 1..size + 1 (one
/// line); a law's column programs (f, df/dq, df/dv) equal the tree's own evaluation at a few
/// points (both NaN, or within 1e-9 relative), and its fully parenthesised text
/// (muparser_text) parses back to a tree with the same values.
void check_expression(std::string_view text);

}  // namespace phasespace::fuzz
