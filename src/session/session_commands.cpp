#include "session/session_commands.h"
#include "core/text.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "core/format.h"
#include "core/message.h"
#include "toml/text.h"

namespace phasespace::session {
namespace {

using nlohmann::json;

struct CommandHelp {
    std::string_view name, usage, summary, details;
};

constexpr CommandHelp kHelp[] = {
    {"set", "set KEY VALUE",
     "set a scene key (sim.dt, model.k, figure.theme, panel[0].overlays, ...)",
     "VALUE is TOML (a bare word is a string); KEY=VALUE works too. Validated exactly as a "
     "scene file and --set are. When the scene gives sim.duration, set sim.dt keeps the "
     "simulated time; when it gives sim.steps, the step count. Setting sim.duration or "
     "sim.steps sets the clock."},
    {"scheme", "scheme NAME[,NAME...]", "the schemes to run (sets sim.schemes)",
     "Registry names (see phasespace schemes), \"lecture\" or \"all\", comma-separated; "
     "panels that name other schemes make it fail."},
    {"step", "step [N]", "advance every run N steps (default 1)",
     "With sim.duration and several sim.dt values a step is a different time for each run: "
     "use run T."},
    {"run", "run T", "advance every run T simulated seconds",
     "A run at time step dt shows round(t / dt) steps, as sim.duration = t would."},
    {"reset", "reset", "back to t = 0, keeping every setting", ""},
    {"show", "show",
     "per run: step, t, q, v, energy and its drift, det M, spectral radius, verdict",
     "q, v and the energy are the first spring's (the first initial state at the first m, "
     "k, c); drift = E / E(0) - 1; det M, the spectral radius and the verdict are the step "
     "matrix's at that spring."},
    {"render", "render [PATH]", "write the current figure as a PNG",
     "PATH is a .png file or a folder (default output/) that receives the scene's output "
     "name."},
    {"animate", "animate PATH", "animate the runs from t = 0 to now",
     "PATH ending in .gif, .mp4 or .webm gives that; anything else is a folder of PNG "
     "frames. The scene's [animation] table sets the timing."},
    {"save", "save PATH", "write the current scene (with its time) as a scene file",
     "phasespace render PATH draws the same figure, byte for byte."},
    {"help", "help [COMMAND]", "list the commands, or explain one", ""},
    {"quit", "quit", "end the session (so does the end of input; exit works too)", ""},
};

const CommandHelp* find_help(std::string_view name) {
    if (name == "exit") name = "quit";
    for (const CommandHelp& h : kHelp)
        if (h.name == name) return &h;
    return nullptr;
}

std::string_view trim(std::string_view s) { return phasespace::trim(s, " \t\n\v\f\r"); }

std::string unknown_command(std::string_view name) {
    std::string names;
    for (const CommandHelp& h : kHelp) names += (names.empty() ? "" : ", ") + std::string(h.name);
    return "unknown command '" + std::string(name) + "' (commands: " + names + ")";
}

/// A whole-text integer, or nothing.
std::optional<std::int64_t> parse_int(std::string_view text) {
    std::int64_t x = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
    if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
    return x;
}

std::optional<double> parse_double(std::string_view text) {
    double x = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
    if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
    return x;
}

/// "KEY VALUE", "KEY=VALUE" or "KEY = VALUE" -> key, value.
std::pair<std::string, std::string> split_set(const Command& c) {
    const std::string_view args = c.args;
    const std::size_t cut = args.find_first_of(" \t=");
    if (args.empty() || cut == 0) {
        throw InvalidInput(c.text() + ": expected set KEY VALUE (e.g. set sim.dt 0.05)");
    }
    const std::string key(args.substr(0, cut));
    std::string_view value = cut == std::string_view::npos ? "" : trim(args.substr(cut));
    if (!value.empty() && value.front() == '=') value = trim(value.substr(1));
    if (value.empty()) throw InvalidInput(c.text() + ": expected a value after " + key);
    return {key, std::string(value)};
}

void no_args(const Command& c) {
    if (!c.args.empty()) throw InvalidInput(c.text() + ": " + c.name + " takes no argument");
}

std::string describe_clock(Session& s) {
    // "t = 1 s (10 steps at dt = 0.1)"; one entry per time step.
    std::string out;
    std::vector<double> seen;
    for (const RunStatus& r : s.status()) {
        if (std::find(seen.begin(), seen.end(), r.dt) != seen.end()) continue;
        seen.push_back(r.dt);
        char t[64];
        std::snprintf(t, sizeof t, "%.6g", r.t);
        out += (out.empty() ? "" : "; ") + std::string("t = ") + t + " s (" +
               std::to_string(r.step) + (r.step == 1 ? " step" : " steps") +
               " at dt = " + format_number(r.dt) + ")";
    }
    return out;
}

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json runs_json(Session& s) {
    json runs = json::array();
    for (const RunStatus& r : s.status()) {
        runs.push_back({{"scheme", r.scheme},
                        {"dt", r.dt},
                        {"step", r.step},
                        {"t", r.t},
                        {"q", number_or_null(r.q)},
                        {"v", number_or_null(r.v)},
                        {"energy", number_or_null(r.energy)},
                        {"energy0", number_or_null(r.energy0)},
                        {"drift", number_or_null(r.drift)},
                        {"det", number_or_null(r.det)},
                        {"spectral_radius", number_or_null(r.spectral_radius)},
                        {"verdict", r.verdict},
                        {"springs", r.springs},
                        {"diverged", r.diverged}});
    }
    return runs;
}

std::string toml_of(const json& v) {
    switch (v.type()) {
        case json::value_t::string:
            return tomlio::toml_string(v.get<std::string>());
        case json::value_t::boolean:
            return v.get<bool>() ? "true" : "false";
        case json::value_t::number_integer:
        case json::value_t::number_unsigned:
            return v.dump();
        case json::value_t::number_float:
            return tomlio::toml_number(v.get<double>());
        case json::value_t::array: {
            std::string out = "[";
            for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + toml_of(v[i]);
            return out + "]";
        }
        case json::value_t::object: {
            std::string out = "{";
            bool first = true;
            for (const auto& [k, x] : v.items()) {
                out += (first ? "" : ", ") + tomlio::toml_string(k) + " = " + toml_of(x);
                first = false;
            }
            return out + "}";
        }
        default:
            throw InvalidInput("a JSON null has no TOML value");
    }
}

/// The fields of one JSON command, and the ones read so far (the fields it takes).
class JsonFields {
  public:
    JsonFields(const json& j, std::string name) : j_(j), name_(std::move(name)) {}

    const json* field(const char* name) {
        allowed_.insert(name);
        const auto it = j_.find(name);
        return it == j_.end() ? nullptr : &*it;
    }
    [[noreturn]] void fail(const std::string& what) const {
        throw InvalidInput(name_ + ": " + what);
    }
    std::string string_field(const char* name, bool required) {
        const json* f = field(name);
        if (!f) {
            if (required) fail(std::string("expected \"") + name + "\"");
            return std::string();
        }
        if (!f->is_string()) fail(std::string("\"") + name + "\" must be a string");
        return f->get<std::string>();
    }
    /// Refuses a field no read asked for, naming the ones that were.
    void check_unknown() const {
        for (const auto& [k, v] : j_.items()) {
            if (allowed_.count(k)) continue;
            std::string fields;
            for (const std::string& a : allowed_) {
                if (a != "cmd" && a != "id") fields += (fields.empty() ? "" : ", ") + a;
            }
            fail("unknown field \"" + k + "\" (" +
                 (fields.empty() ? std::string("it takes none") : "fields: " + fields) + ")");
        }
    }

  private:
    const json& j_;
    std::string name_;
    std::set<std::string> allowed_ = {"cmd", "id"};
};

json parse_json_object(std::string_view line) {
    json j;
    try {
        j = json::parse(line);
    } catch (const json::exception& e) {
        // parse_error, and out_of_range for a number past a double (1e3080; found by
        // tests/fuzz/command_fuzz.cpp)
        std::string what = e.what();
        if (const std::size_t at = what.find("] "); at != std::string::npos) what.erase(0, at + 2);
        throw InvalidInput("invalid JSON: " + what);
    }
    if (!j.is_object()) throw InvalidInput("expected a JSON object such as {\"cmd\":\"show\"}");
    return j;
}

/// scheme's "names": a string or an array of strings, as the comma-separated list.
std::string scheme_names_arg(JsonFields& fields) {
    const json* names = fields.field("names");
    if (!names) fields.fail("expected \"names\": a string or an array of scheme names");
    if (names->is_string()) return names->get<std::string>();
    if (!names->is_array()) fields.fail("\"names\" must be a string or an array of strings");
    std::string args;
    for (const json& x : *names) {
        if (!x.is_string()) fields.fail("\"names\" must hold strings");
        if (!args.empty()) args += ',';
        args += x.get<std::string>();
    }
    return args;
}

/// The argument text of command `n` from the fields it takes.
std::string json_args(const std::string& n, JsonFields& fields) {
    if (n == "set") {
        const std::string key = fields.string_field("key", true);
        const json* value = fields.field("value");
        if (!value || value->is_null()) fields.fail("expected \"value\"");
        return key + " " + toml_of(*value);
    }
    if (n == "scheme") return scheme_names_arg(fields);
    if (n == "step") {
        const json* f = fields.field("n");
        if (!f) return {};
        if (!f->is_number_integer()) fields.fail("\"n\" must be an integer");
        return f->dump();
    }
    if (n == "run") {
        const json* f = fields.field("t");
        if (!f || !f->is_number()) fields.fail("expected \"t\": simulated seconds");
        return f->is_number_float() ? format_number(f->get<double>()) : f->dump();
    }
    if (n == "render") return fields.string_field("path", false);
    if (n == "animate" || n == "save") return fields.string_field("path", true);
    if (n == "help") return fields.string_field("command", false);
    return {};
}

}  // namespace

const std::vector<std::string>& command_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> out;
        for (const CommandHelp& h : kHelp) out.emplace_back(h.name);
        out.emplace_back("exit");
        return out;
    }();
    return names;
}

std::string help_text(std::string_view command) {
    command = trim(command);
    if (command.empty()) {
        std::string out = "commands (one per line; help COMMAND for more):\n";
        for (const CommandHelp& h : kHelp) {
            std::string usage(h.usage);
            usage.resize(std::max<std::size_t>(usage.size(), 24), ' ');
            out += "  " + usage + "  " + std::string(h.summary) + "\n";
        }
        out += "After set, scheme, step, run and reset the preview PNG is rewritten.";
        return out;
    }
    const CommandHelp* h = find_help(command);
    if (!h) throw InvalidInput("help " + std::string(command) + ": " + unknown_command(command));
    std::string out = std::string(h->usage) + ": " + std::string(h->summary) + ".";
    if (!h->details.empty()) out += "\n" + std::string(h->details);
    return out;
}

Command parse_command(std::string_view line) {
    line = trim(line);
    Command c;
    if (line.empty() || line.front() == '#') return c;
    const std::size_t cut = line.find_first_of(" \t");
    c.name = std::string(line.substr(0, cut));
    if (cut != std::string_view::npos) c.args = std::string(trim(line.substr(cut)));
    return c;
}

std::string toml_of_json(std::string_view text) { return toml_of(json::parse(text)); }

Command parse_json_command(std::string_view line) {
    const json j = parse_json_object(line);
    Command c;
    if (const auto id = j.find("id"); id != j.end()) c.id = id->dump();
    const auto cmd = j.find("cmd");
    if (cmd == j.end() || !cmd->is_string()) {
        throw InvalidInput("expected \"cmd\": a command name such as \"show\"");
    }
    c.name = cmd->get<std::string>();
    if (!find_help(c.name)) throw InvalidInput(unknown_command(c.name));
    JsonFields fields(j, c.name);
    c.args = json_args(c.name, fields);
    fields.check_unknown();
    return c;
}

Reply execute(Session& s, const Command& c) {
    const auto start = std::chrono::steady_clock::now();
    Reply r;
    r.name = c.name == "exit" ? "quit" : c.name;
    r.command = c.text();
    r.id = c.id;
    const std::string text = c.text();
    try {
        if (c.name == "set") {
            const auto [key, value] = split_set(c);
            s.set(key, value, text);
            r.changed = true;
        } else if (c.name == "scheme") {
            if (c.args.empty()) throw InvalidInput(text + ": expected scheme NAME[,NAME...]");
            s.set_schemes(c.args, text);
            r.changed = true;
        } else if (c.name == "step") {
            const std::optional<std::int64_t> n = c.args.empty() ? 1 : parse_int(c.args);
            if (!n || *n < 0) {
                throw InvalidInput(text + ": expected a whole number of steps >= 0, got '" +
                                   c.args + "'");
            }
            s.step(*n, text);
            r.changed = true;
        } else if (c.name == "run") {
            const std::optional<double> t = parse_double(c.args);
            if (!t || !std::isfinite(*t) || *t < 0) {
                throw InvalidInput(text + ": expected a simulated time T >= 0 [s], got '" + c.args +
                                   "'");
            }
            s.run(*t, text);
            r.changed = true;
        } else if (c.name == "reset") {
            no_args(c);
            s.reset();
            r.changed = true;
        } else if (c.name == "show") {
            no_args(c);
            r.show = true;
        } else if (c.name == "render") {
            r.output = s.render(c.args);
        } else if (c.name == "animate") {
            if (c.args.empty()) throw InvalidInput(text + ": expected animate PATH");
            r.output = c.args;
            r.frames = s.animate(c.args);
        } else if (c.name == "save") {
            if (c.args.empty()) throw InvalidInput(text + ": expected save PATH");
            s.save(c.args);
            r.output = c.args;
        } else if (c.name == "help") {
            r.help = help_text(c.args);
        } else if (c.name == "quit" || c.name == "exit") {
            no_args(c);
            r.quit = true;
        } else {
            throw InvalidInput(unknown_command(c.name));
        }
    } catch (const Error& e) {
        r.ok = false;
        r.changed = false;
        const std::string what = e.what();
        // Every message names the command; the session's own checks start with it already.
        r.error = core::bounded_line(
            what.starts_with(text) || what.starts_with(c.name + ":") ? what : text + ": " + what);
    } catch (const std::exception& e) {
        r.ok = false;
        r.changed = false;
        r.error = core::bounded_line(text + ": " + e.what());
    }
    r.ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return r;
}

std::string show_table(const std::vector<RunStatus>& runs) {
    const std::vector<std::string> head = {"scheme", "dt",    "step",  "t",      "q",      "v",
                                           "energy", "drift", "det M", "radius", "verdict"};
    std::vector<std::vector<std::string>> rows = {head};
    for (const RunStatus& r : runs) {
        rows.push_back({r.scheme, format_number(r.dt), std::to_string(r.step), format_number(r.t),
                        format_number(r.q), format_number(r.v), format_number(r.energy),
                        format_number(r.drift), format_number(r.det),
                        format_number(r.spectral_radius), r.verdict});
    }
    std::vector<std::size_t> width(head.size(), 0);
    for (const auto& row : rows)
        for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
    std::string out;
    for (const auto& row : rows) {
        std::string line;
        for (std::size_t i = 0; i < row.size(); ++i) {
            std::string cell = row[i];
            if (i + 1 < row.size()) cell.resize(width[i] + 2, ' ');
            line += cell;
        }
        out += line + "\n";
    }
    if (!runs.empty() && runs.front().springs > 1) {
        std::size_t diverged = 0;
        for (const RunStatus& r : runs) diverged += r.diverged;
        out += "q, v, energy: the first of " + std::to_string(runs.front().springs) +
               " springs per run";
        if (diverged) out += "; " + std::to_string(diverged) + " springs diverged in all";
        out += "\n";
    }
    out.pop_back();
    return out;
}

std::string reply_text(const Reply& r, Session& s) {
    if (!r.ok) return {};
    char ms[32];
    std::snprintf(ms, sizeof ms, "%.0f ms", r.ms);
    if (r.changed) {
        std::string out = describe_clock(s);
        if (!s.preview_path().empty()) out += ": " + s.preview_path().string() + ", " + ms;
        return out;
    }
    if (r.show) return show_table(s.status());
    if (!r.help.empty()) return r.help;
    if (r.name == "animate") {
        return "wrote " + r.output.string() + " (" + std::to_string(r.frames) + " frames), " + ms;
    }
    if (r.name == "render") return "wrote " + r.output.string() + ", " + ms;
    if (r.name == "save") return "saved " + r.output.string();
    return {};
}

std::string reply_json(const Reply& r, Session& s) {
    json out;
    if (r.id) out["id"] = json::parse(*r.id);
    out["ok"] = r.ok;
    out["cmd"] = r.name.empty() ? json(nullptr) : json(r.name);
    if (!r.ok) out["error"] = r.error;
    if (r.changed && !s.preview_path().empty()) out["preview"] = s.preview_path().string();
    if (!r.output.empty()) out["path"] = r.output.string();
    if (r.name == "animate" && r.ok) out["frames"] = r.frames;
    if (!r.help.empty()) out["help"] = r.help;
    if (r.quit) out["quit"] = true;
    out["ms"] = std::round(r.ms * 10) / 10;
    out["runs"] = runs_json(s);
    return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace phasespace::session
