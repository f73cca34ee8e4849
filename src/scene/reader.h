#pragma once
// Reading the nodes of one scene document: every value checked where it is read, every error
// an InvalidInput located at the offending node ("file:line:column: key: what").

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/names.h"
#include "toml/include.h"

namespace phasespace::scene::detail {

/// The source name of nodes an override sets ("--set sim.dt=0.05").
inline constexpr std::string_view kOverridePrefix = "--set ";

/// A key as messages show it: at most 64 characters (a longer one is cut, its length given).
std::string shown_key(std::string_view key);

/// "file:line:column" of a region; nodes set by an override are named by the override.
std::string where(const toml::source_region& r, const std::string& fallback);

/// "an integer", "a table", ...: what a node is, for messages.
std::string type_name(const toml::node& n);

/// "a, b, c".
std::string join(std::span<const std::string_view> names);

/// "0.1, 0.05": numbers as the file would write them.
std::string number_list(const std::vector<double>& xs);

/// A table of the file and its key path ("figure", "panel[0]"; "" for the root).
struct Table {
    const toml::table* t = nullptr;  ///< null when the file does not have it
    std::string path;

    const toml::node* get(std::string_view key) const { return t ? t->get(key) : nullptr; }
    std::string key(std::string_view k) const {
        return path.empty() ? std::string(k) : path + "." + std::string(k);
    }
};

/// Reads nodes of one document, throwing InvalidInput located at the offending node.
class Reader {
  public:
    explicit Reader(std::string source) : source_(std::move(source)) {}

    [[noreturn]] void fail(const toml::source_region& r, const std::string& key,
                           const std::string& what) const;
    [[noreturn]] void fail(const toml::node& n, const std::string& key,
                           const std::string& what) const {
        fail(n.source(), key, what);
    }
    /// Fails at the table itself (a missing value, a contradiction between keys).
    [[noreturn]] void fail(const Table& t, const std::string& what) const {
        fail(t.t ? t.t->source() : toml::source_region{}, t.path, what);
    }
    [[noreturn]] void expected(const toml::node& n, const std::string& key,
                               const std::string& what) const {
        fail(n, key, "expected " + what + ", got " + type_name(n));
    }

    /// Rejects keys not in `allowed`, naming the ones that are.
    void check_keys(const Table& t, std::span<const std::string_view> allowed,
                    const std::string& table_name) const;

    Table table(const toml::node* n, const std::string& key) const;

    double number(const toml::node& n, const std::string& key) const;
    double finite(const toml::node& n, const std::string& key) const;
    /// A finite number in [lo, hi] (`unit` for the message).
    double finite_in(const toml::node& n, const std::string& key, double lo, double hi,
                     const std::string& unit = "") const;
    double positive(const toml::node& n, const std::string& key) const;
    std::int64_t integer(const toml::node& n, const std::string& key) const;
    std::int64_t integer_in(const toml::node& n, const std::string& key, std::int64_t lo,
                            std::int64_t hi, const std::string& unit = "") const;
    std::int64_t integer_at_least(const toml::node& n, const std::string& key,
                                  std::int64_t lo) const;
    bool boolean(const toml::node& n, const std::string& key) const;
    /// A string of at most kMaxStringBytes.
    std::string string(const toml::node& n, const std::string& key) const;
    static constexpr std::size_t kMaxStringBytes = 4096;
    /// One of the names of `names`.
    template <class E, std::size_t N>
    E choice(const toml::node& n, const std::string& key, const NameTable<E, N>& names) const {
        if (!n.is_string()) expected(n, key, "one of " + names.quoted_list());
        const std::string s = n.as_string()->get();
        if (const std::optional<E> e = names.find(s)) return *e;
        fail(n, key, names.unknown_message(s));
    }
    /// A [a, b] array of two finite numbers; `form` names them ("[min, max]").
    std::array<double, 2> pair(const toml::node& n, const std::string& key,
                               const std::string& form) const;
    /// [min, max] with min < max (or min <= max when `allow_equal`).
    std::array<double, 2> range(const toml::node& n, const std::string& key,
                                bool allow_equal) const;

  private:
    std::string source_;
};

}  // namespace phasespace::scene::detail
