#include "fuzz_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/text.h"
#include "embedded/fuzz_base.h"
#include "golden/manifest.h"
#include "io/png.h"
#include "scene/scene.h"
#include "session/session_commands.h"
#include "sim/expression.h"
#include "sim/force.h"

namespace phasespace::fuzz {
namespace {

[[noreturn]] void violated(const std::string& what) { throw PropertyViolation(what); }

/// A user-facing message: one non-empty line starting with one of `prefixes`.
void check_message(const std::string& message, std::initializer_list<std::string_view> prefixes) {
    if (message.empty()) violated("empty error message");
    if (message.find_first_of("\n\r") != std::string::npos) {
        violated("error message spans lines: " + message);
    }
    for (const std::string_view p : prefixes) {
        if (message.starts_with(p)) return;
    }
    violated("error message does not name its source: " + message);
}

/// parse_scene with `overrides`: InvalidInput is an answer; a Scene must round-trip via to_toml.
void parse_and_round_trip(std::string_view text, const std::vector<std::string>& overrides) {
    const std::filesystem::path source{std::string(scene_file_name)};
    scene::Scene s;
    try {
        s = scene::parse_scene(text, source, overrides);
    } catch (const InvalidInput& e) {
        check_message(e.what(), {scene_file_name, "--set "});
        return;
    }
    const std::string written = scene::to_toml(s);
    scene::Scene back;
    try {
        back = scene::parse_scene(written, source);
    } catch (const InvalidInput& e) {
        violated(std::string("to_toml wrote a scene that does not parse: ") + e.what() +
                 "\n--- written:\n" + written);
    }
    if (!(back == s)) violated("to_toml wrote a scene that parses differently:\n" + written);
}

std::uint32_t read_be32(const unsigned char* p) {
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
           std::uint32_t{p[3]};
}

/// CRC-32 of PNG chunks (ISO 3309, reflected polynomial 0xedb88320), bit by bit.
std::uint32_t crc32(const unsigned char* p, std::size_t n) {
    std::uint32_t crc = 0xffffffffu;
    for (std::size_t i = 0; i < n; ++i) {
        crc ^= p[i];
        for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

/// A copy of `png` with the CRC of every complete chunk recomputed.
std::vector<std::byte> with_fixed_crcs(std::span<const std::byte> png) {
    std::vector<std::byte> out(png.begin(), png.end());
    auto* p = reinterpret_cast<unsigned char*>(out.data());
    std::size_t at = 8;
    while (out.size() >= at + 12) {
        const std::uint32_t length = read_be32(p + at);
        if (length > out.size() - at - 12) break;
        const std::uint32_t crc = crc32(p + at + 4, std::size_t{length} + 4);
        for (int i = 0; i < 4; ++i) p[at + 8 + length + i] = (crc >> (24 - 8 * i)) & 0xff;
        at += 12 + std::size_t{length};
    }
    return out;
}

constexpr const char* kPngName = "fuzz.png";

/// decode_png: UnreadableImage is an answer; an image must be non-empty and re-encode to itself.
void decode_and_round_trip(std::span<const std::byte> bytes) {
    io::Image image;
    try {
        image = io::decode_png(bytes, kPngName);
    } catch (const io::UnreadableImage& e) {
        check_message(e.what(), {std::string("cannot read PNG '") + kPngName + "': "});
        if (e.exit_code() != exit_code::unreadable) violated("wrong exit code");
        return;
    }
    if (image.empty()) violated("decode_png returned an empty image");
    if (image.bytes().size() != std::size_t(image.width()) * std::size_t(image.height()) * 4) {
        violated("decoded image size does not match its width and height");
    }
    if (std::size_t(image.width()) * std::size_t(image.height()) > (std::size_t{1} << 20)) return;
    const std::vector<std::byte> png = io::encode_png(image);
    if (!(io::decode_png(png, "re-encoded") == image)) {
        violated("a decoded image does not survive encode_png + decode_png");
    }
}

}  // namespace

void check_scene_text(std::string_view text) { parse_and_round_trip(text, {}); }

void check_overrides(std::string_view text) {
    const std::span<const unsigned char> full = embedded::fuzz_base("full.toml");
    const std::string_view base(reinterpret_cast<const char*>(full.data()), full.size());
    std::vector<std::string> overrides;
    std::size_t start = 0;
    while (start < text.size()) {  // lines end at '\n' or at the end of the text
        std::size_t end = text.find('\n', start);
        if (end == std::string_view::npos) end = text.size();
        overrides.emplace_back(text.substr(start, end - start));
        start = end + 1;
    }
    parse_and_round_trip(base, overrides);
}

void check_png(std::span<const std::byte> bytes) {
    decode_and_round_trip(bytes);
    const std::vector<std::byte> fixed = with_fixed_crcs(bytes);
    if (fixed.size() >= 8 && std::memcmp(fixed.data(), bytes.data(), fixed.size()) != 0) {
        decode_and_round_trip(fixed);
    }
}

void check_manifest(std::string_view text) {
    golden::Manifest m;
    try {
        m = golden::parse_manifest(text, std::filesystem::path(std::string(manifest_file_name)));
    } catch (const InvalidInput& e) {
        check_message(e.what(), {manifest_file_name});
        return;
    }
    std::set<std::string> names;
    for (const golden::Case& c : m.cases) {
        if (c.name.empty()) violated("a case without a name");
        if (!names.insert(c.name).second) violated("two cases named " + c.name);
        if (c.baseline.empty()) violated("case " + c.name + " has no baseline");
        const bool command = !c.argv.empty() || !c.shell.empty();
        if ((c.kind == golden::CaseKind::scene) == command ||
            (!c.argv.empty() && !c.shell.empty())) {
            violated("case " + c.name + " is not exactly one of scene, argv, shell");
        }
        if (c.kind == golden::CaseKind::scene && c.scene.empty()) {
            violated("scene case " + c.name + " has no scene");
        }
        if (!(c.timeout > 0)) violated("case " + c.name + " has a timeout <= 0");
    }
}

void check_commands(std::string_view text) {
    const std::vector<std::string>& known = session::command_names();
    std::size_t start = 0;
    while (start <= text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string_view::npos) end = text.size();
        const std::string_view line = text.substr(start, end - start);
        start = end + 1;
        try {
            const session::Command c = session::parse_command(line);
            // the language's whitespace (session_commands.cpp): space, tab, CR, LF, VT, FF
            const std::string_view trimmed = trim(line, " \t\n\v\f\r");
            if (!c.name.empty()) {
                if (!trimmed.starts_with(c.name)) {
                    violated("command name '" + c.name + "' is not the line's first word");
                }
                if (c.args != trim(c.args, " \t\n\v\f\r"))
                    violated("arguments not trimmed: " + c.args);
            }
        } catch (const InvalidInput& e) {
            check_message(e.what(), {""});
        }
        try {
            const session::Command c = session::parse_json_command(line);
            if (std::find(known.begin(), known.end(), c.name) == known.end()) {
                violated("JSON request parsed to an unknown command '" + c.name + "'");
            }
        } catch (const InvalidInput& e) {
            check_message(e.what(), {""});
        }
    }
}

namespace {

/// a and b agree: both NaN, equal (infinities too), or within 1e-9 relative.
bool same_value(double a, double b) {
    if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
    if (a == b) return true;
    return std::fabs(a - b) <= 1e-9 * std::max(std::fabs(a), std::fabs(b));
}

}  // namespace

void check_expression(std::string_view text) {
    sim::ForcePtr law;
    try {
        law = sim::ForceLaw::make(std::string(text), {"a", "b"});
    } catch (const sim::ExpressionError& e) {
        if (e.column < 1 || e.column > text.size() + 1)
            throw PropertyViolation("expression error column " + std::to_string(e.column) +
                                    " outside 1.." + std::to_string(text.size() + 1));
        if (std::string_view(e.what()).find('\n') != std::string_view::npos)
            throw PropertyViolation("expression error of more than one line");
        return;
    }
    if (law->preset() != sim::ForcePreset::expression) return;
    const double qs[] = {-1.25, 0, 0.5}, vs[] = {0.75, -2, 0};
    constexpr std::size_t n = 3;
    const double m[n] = {1, 2, 0.5}, k[n] = {1, -3, 2}, c[n] = {0.1, 0, 1}, a[n] = {2, 0.5, -1},
                 b[n] = {-0.5, 3, 1};
    sim::ForceColumns cols{.m = m, .k = k, .c = c, .p = {a, b}};
    const auto eval = law->evaluator();
    eval->bind(cols, n);
    double f[n], fq[n], fv[n];
    eval->force(0.3, qs, vs, f);
    eval->jacobian(0.3, qs, vs, fq, fv);
    // the parenthesised text may be longer than a user's expression may be, and nest deeper
    // (the limits are for what a user writes): only the nesting limit may refuse it
    const std::string text_back = sim::muparser_text(*law->tree());
    sim::ExprPtr back;
    try {
        back = sim::parse_expression(text_back, law->variables(), text_back.size());
    } catch (const sim::ExpressionError& e) {
        if (std::string_view(e.what()).find("nested deeper than") == std::string_view::npos)
            throw PropertyViolation(std::string("the parenthesised text does not parse back: ") +
                                    e.what());
    }
    for (std::size_t i = 0; i < n; ++i) {
        const std::vector<double> x = {0.3, qs[i], vs[i], m[i], k[i], c[i], a[i], b[i]};
        const double tf = sim::evaluate(*law->tree(), x);
        if (!same_value(f[i], tf) || (back && !same_value(sim::evaluate(*back, x), tf)))
            throw PropertyViolation("the column program's force differs from the tree's");
        if (!same_value(fq[i], sim::evaluate(*law->tree_dq(), x)) ||
            !same_value(fv[i], sim::evaluate(*law->tree_dv(), x)))
            throw PropertyViolation("the column program's derivative differs from the tree's");
    }
}

}  // namespace phasespace::fuzz
