#pragma once
// The command language of `phasespace interactive`: lines ("set sim.dt 0.05") or JSON objects
// ({"cmd":"set","key":"sim.dt","value":0.05}) -> Session calls -> replies as text or JSON.
// No terminal I/O here (see app/interactive.cpp).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "session/session.h"

namespace phasespace::session {

/// One command: its name and its argument text as a line would give them.
struct Command {
    std::string name;  ///< "set", "step", ...; empty for a blank or comment line
    std::string args;  ///< the rest of the line, trimmed
    /// JSON mode: the request's "id", as JSON text, echoed in the reply
    std::optional<std::string> id;

    /// The command as a line ("set sim.dt 0.05"), for messages.
    std::string text() const { return args.empty() ? name : name + " " + args; }
};

/// The outcome of one command.
struct Reply {
    std::string name;     ///< the command's name
    std::string command;  ///< the command as a line
    std::optional<std::string> id;
    bool ok = true;
    std::string error;             ///< one line, naming the command, when !ok
    bool changed = false;          ///< the picture changed (and the preview was rewritten)
    std::filesystem::path output;  ///< render, animate, save: the file or folder written
    std::int64_t frames = 0;       ///< animate
    bool show = false;             ///< show: the runs are the answer
    std::string help;              ///< help: the text
    bool quit = false;
    double ms = 0;  ///< wall time from the command to its outputs on disk
};

/// The command names, in help order.
const std::vector<std::string>& command_names();

/// `help` (every command, one line each) or `help COMMAND`; throws InvalidInput for an
/// unknown command.
std::string help_text(std::string_view command = {});

/// A line as a command: the first word and the rest. Blank lines and lines starting with '#'
/// give an empty name.
Command parse_command(std::string_view line);

/// A JSON object {"cmd": NAME, ...fields} as a command (fields per command: set key, value;
/// scheme names; step n; run t; render path; animate path; save path; help command; and "id"
/// for any). Throws InvalidInput for invalid JSON, a missing or unknown field, a wrong type.
Command parse_json_command(std::string_view line);

/// The TOML text of a JSON value (JSON strings become TOML strings); throws InvalidInput for
/// null.
std::string toml_of_json(std::string_view json);

/// Runs `command` on `session`. Never throws for a bad command, value or failed output: the
/// reply carries the error and the session stays as it was.
Reply execute(Session& session, const Command& command);

/// The plain-text output of a successful reply ("" when there is nothing to say); the error
/// of a failed one is reply.error.
std::string reply_text(const Reply& reply, Session& session);

/// The JSON reply, one line: ok, cmd, error, and the show data ("runs") of the session.
std::string reply_json(const Reply& reply, Session& session);

/// The `show` table of `runs`.
std::string show_table(const std::vector<RunStatus>& runs);

}  // namespace phasespace::session
