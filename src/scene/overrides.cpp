// --set KEY=VALUE: overrides written into the document before it is read, each node
// carrying the override as its source so that messages name it.

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/text.h"
#include "scene/parse_impl.h"
#include "toml/guard.h"
#include "toml/text.h"

namespace phasespace::scene::detail {
namespace {

/// "panel[0].kind" and "panel.0.kind" -> {"panel", "0", "kind"}.
std::vector<std::string> split_key_path(std::string_view path, const std::string& label) {
    std::string normal;
    for (const char ch : path) {
        if (ch == '[') {
            normal += '.';
        } else if (ch != ']') {
            normal += ch;
        }
    }
    std::vector<std::string> out;
    std::size_t start = 0;
    while (true) {
        const std::size_t end = normal.find('.', start);
        std::string seg(trim(std::string_view(normal).substr(start, end - start)));
        if (seg.empty())
            throw InvalidInput(one_line(label + ": empty key in '" + std::string(path) + "'"));
        out.push_back(std::move(seg));
        if (end == std::string::npos) return out;
        start = end + 1;
    }
}

bool is_index(const std::string& s) {
    return !s.empty() && s.size() < 10 &&
           std::all_of(s.begin(), s.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
}

/// The value of an override as a one-key document named by the override, so that its node
/// carries the override as its source; a value that is not TOML is a string.
toml::table parse_override_value(std::string_view value, const std::string& label) {
    const std::string text = "v = " + std::string(value);
    try {
        if (!tomlio::find_toml_hazard(text)) {  // else it is not TOML: a string
            toml::table doc = toml::parse(text, std::string_view(label));
            if (doc.size() == 1 && doc.get("v")) return doc;
        }
    } catch (const toml::parse_error&) {
    }
    try {
        return toml::parse("v = " + tomlio::toml_string(value), std::string_view(label));
    } catch (const toml::parse_error& e) {
        throw InvalidInput(one_line(label + ": " + std::string(e.description())));
    }
}

/// Moves `node` into `table[key]`.
void put(toml::table& table, const std::string& key, toml::node&& node) {
    std::move(node).visit([&](auto&& n) { table.insert_or_assign(key, std::move(n)); });
}

void put(toml::array& array, std::size_t index, toml::node&& node) {
    std::move(node).visit([&](auto&& n) {
        if (index == array.size()) {
            array.push_back(std::move(n));
        } else {
            array.replace(array.cbegin() + static_cast<std::ptrdiff_t>(index), std::move(n));
        }
    });
}

}  // namespace

void apply_override(toml::table& root, const std::string& text) {
    const std::string label = std::string(kOverridePrefix) + text;
    const std::size_t eq = text.find('=');
    if (eq == std::string::npos) throw InvalidInput(one_line(label + ": expected key.path=value"));
    const std::vector<std::string> path = split_key_path(trim(text.substr(0, eq)), label);
    toml::table value = parse_override_value(trim(std::string_view(text).substr(eq + 1)), label);
    toml::node* cur = &root;
    std::string at;  // the key path walked so far
    for (std::size_t i = 0; i < path.size(); ++i) {
        const std::string& seg = path[i];
        const bool last = i + 1 == path.size();
        // a missing table (or array, when indexed) is created, carrying the override's source
        toml::table fresh = parse_override_value(
            !last && is_index(path[i + 1]) ? std::string_view("[]") : std::string_view("{}"),
            label);
        toml::node& next = last ? *value.get("v") : *fresh.get("v");
        if (toml::table* t = cur->as_table()) {
            if (last || !t->get(seg)) put(*t, seg, std::move(next));
            cur = t->get(seg);
        } else if (toml::array* a = cur->as_array()) {
            if (!is_index(seg)) {
                throw InvalidInput(one_line(label + ": " + at +
                                            " is an array; expected an index, got '" + seg + "'"));
            }
            const std::size_t index = std::stoul(seg);
            if (index > a->size()) {
                throw InvalidInput(one_line(label + ": " + at + " has " +
                                            std::to_string(a->size()) + " entries; index " + seg +
                                            " is past the end"));
            }
            if (last || index == a->size()) put(*a, index, std::move(next));
            cur = a->get(index);
        } else {
            throw InvalidInput(
                one_line(label + ": " + at + " is " + type_name(*cur) + ", not a table"));
        }
        at += (at.empty() ? "" : ".") + seg;
    }
}

}  // namespace phasespace::scene::detail
