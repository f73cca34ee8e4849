#pragma once
// `serve` and `golden review` run in a second executable, phasespace-serve: the HTTP server
// (cpp-httplib, with the OpenSSL, brotli and zlib Debian builds it with) is linked there only,
// so that every other command starts without loading them (about 11 ms of CPU per process
// measured here). The phasespace executable hands those two commands over before it does
// anything else: the same arguments, the same process (exec), so signals, exit codes and the
// standard streams are the server's own.

namespace phasespace::app {

/// Whether these arguments are a command phasespace-serve runs (`serve ...`,
/// `golden review ...`).
bool runs_in_server_binary(int argc, char** argv);

/// Replaces the process with phasespace-serve (beside this executable, or installed in
/// ../libexec/phasespace/) given `argv`; returns only where that fails, with exit code 5 (the
/// environment) after one line naming where it looked.
int exec_server_binary(char** argv);

}  // namespace phasespace::app
