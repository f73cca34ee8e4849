#pragma once
// The one convention for naming an enumeration's values in files, on the command line and in
// messages: a table of (value, name) pairs, chosen once and read both ways.
//
//   inline constexpr auto kThemeNames = name_table<Theme>({{Theme::light, "light"}, ...});
//   kThemeNames.name_of(Theme::dark)  -> "dark"
//   kThemeNames.parse("dim")          -> throws InvalidInput: expected one of "light" or ...
//   kThemeNames.bar_list()            -> "light|dark" (for help texts)

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/text.h"

namespace phasespace {

/// "a", "b" or "c": names for messages.
inline std::string quoted_list(std::span<const std::string_view> names) {
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
        // appended piecewise: GCC 12 at -O3 reports a false -Wrestrict for "x" + std::string
        out += '"';
        out += names[i];
        out += '"';
    }
    return out;
}

template <class E>
struct Named {
    E value;
    std::string_view name;
};

template <class E, std::size_t N>
struct NameTable {
    std::array<Named<E>, N> entries;

    constexpr auto begin() const { return entries.begin(); }
    constexpr auto end() const { return entries.end(); }
    constexpr std::size_t size() const { return N; }

    /// The name of `value`; "?" when the table does not have it.
    constexpr std::string_view name_of(E value) const {
        for (const Named<E>& e : entries) {
            if (e.value == value) return e.name;
        }
        return "?";
    }

    /// The value named `name` (exact, case-sensitive), or nothing.
    constexpr std::optional<E> find(std::string_view name) const {
        for (const Named<E>& e : entries) {
            if (e.name == name) return e.value;
        }
        return std::nullopt;
    }

    /// The value named `name`; throws InvalidInput with unknown_message(name).
    E parse(std::string_view name) const {
        if (const std::optional<E> e = find(name)) return *e;
        throw InvalidInput(one_line(unknown_message(name)));
    }

    /// "expected one of "a", "b" or "c", got "x"": why `name` is not one of the names.
    std::string unknown_message(std::string_view name) const {
        std::string what = "expected one of " + quoted_list() + ", got \"";
        what += name;
        what += '"';
        return what;
    }

    /// "a", "b" or "c": the names for messages.
    std::string quoted_list() const {
        std::array<std::string_view, N> names;
        for (std::size_t i = 0; i < N; ++i) names[i] = entries[i].name;
        return phasespace::quoted_list(names);
    }

    /// a|b|c: the names for usage lines and help texts.
    std::string bar_list() const {
        std::string out;
        for (std::size_t i = 0; i < N; ++i) {
            if (i > 0) out += '|';
            out += entries[i].name;
        }
        return out;
    }
};

/// A NameTable from a braced list: name_table<Theme>({{Theme::light, "light"}, ...}).
template <class E, std::size_t N>
constexpr NameTable<E, N> name_table(const Named<E> (&entries)[N]) {
    NameTable<E, N> t{};
    for (std::size_t i = 0; i < N; ++i) t.entries[i] = entries[i];
    return t;
}

}  // namespace phasespace
