#pragma once
// The property of the `request` fuzz target: the request checks of `phasespace serve`
// (server/requests.h) on arbitrary header and body text.

#include <string_view>

namespace phasespace::fuzz {

/// `text`'s lines are a Host header, an Origin header, a Cookie header, an error message and
/// the rest a scene text / JSON body. None of the checks throws; an accepted Host names the
/// port; an accepted Origin is http:// + an accepted host; a cookie value is a part of the header
/// without ';'; a located message starts with "fuzz.toml:LINE:COLUMN:"; a key location is
/// within the text; json_error gives a JSON object whose "error" is the message (when it is
/// UTF-8); refuse_file_key throws only InvalidInput, and for every key ending in "output".
/// Throws PropertyViolation (fuzz_checks.h) otherwise.
void check_request(std::string_view text);

}  // namespace phasespace::fuzz
