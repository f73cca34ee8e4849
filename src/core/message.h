#pragma once
// One bounded error line: what every command, the watch loop, the interactive session and the
// server say when something fails, whatever the input quoted in the message; and what was asked,
// for the line an out-of-memory gives.

#include <string>
#include <string_view>

namespace phasespace::core {

/// `text` as one bounded line: line breaks and other control characters become spaces, a run of
/// more than 256 characters without a blank (a 100 MB scene line, a 4 MB tableau quoted by a
/// message) is cut to its first 96 and its length, and the whole line to 4096 characters.
std::string bounded_line(std::string_view text);

/// Names what the command is about to allocate, in its user's terms ("16000000 initial states
/// of --ensemble grid:4000:4000:-1:1:-1:1, about 256 MB"), for the out-of-memory line: an
/// allocation that fails names what was asked, not std::bad_alloc. Each call replaces the last.
void name_request(std::string what);

/// What name_request named last ("" before any call).
std::string named_request();

}  // namespace phasespace::core
