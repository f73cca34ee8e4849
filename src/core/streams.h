#pragma once
// The process's standard streams: opened onto /dev/null when the caller left them closed (so
// that no file or pipe the program opens later becomes fd 0, 1 or 2 by accident), which of
// them were closed, and the signals that would kill the process on a failed write (SIGPIPE,
// SIGXFSZ) ignored so that the write itself fails with EPIPE or EFBIG and is reported.

namespace phasespace::core {

/// Call first in main, before any file or pipe is opened: opens /dev/null onto each closed fd
/// 0-2 (remembering which), and ignores SIGPIPE and SIGXFSZ.
void prepare_standard_streams();

/// Whether standard output was closed when the process started (then an output named
/// /dev/stdout cannot be written).
bool stdout_was_closed();

/// Marks standard output as carrying an output's bytes (-o /dev/stdout, -o -): messages that
/// would go to stdout (the written path) are then left out.
void claim_stdout();
/// Whether claim_stdout was called.
bool stdout_claimed();

}  // namespace phasespace::core
