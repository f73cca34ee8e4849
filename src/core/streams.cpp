#include "core/streams.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <csignal>

namespace phasespace::core {
namespace {

std::atomic<bool> g_stdout_closed{false};
std::atomic<bool> g_stdout_claimed{false};

}  // namespace

void prepare_standard_streams() {
    for (int fd = 0; fd <= 2; ++fd) {
        if (::fcntl(fd, F_GETFD) != -1) continue;
        // open() returns the lowest free fd: this one
        const int opened = ::open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY);
        if (opened >= 0 && opened != fd) {
            ::dup2(opened, fd);
            ::close(opened);
        }
        if (fd == 1) g_stdout_closed = true;
    }
    std::signal(SIGPIPE, SIG_IGN);
    std::signal(SIGXFSZ, SIG_IGN);
}

bool stdout_was_closed() { return g_stdout_closed; }

void claim_stdout() { g_stdout_claimed = true; }

bool stdout_claimed() { return g_stdout_claimed; }

}  // namespace phasespace::core
