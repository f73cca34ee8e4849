#include "app/server_binary.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>

#include "core/error.h"

namespace phasespace::app {

bool runs_in_server_binary(int argc, char** argv) {
    if (argc < 2) return false;
    const std::string command = argv[1];
    return command == "serve" ||
           (command == "golden" && argc > 2 && std::string(argv[2]) == "review");
}

int exec_server_binary(char** argv) {
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) {
        std::cerr << "phasespace: error: cannot find this executable (/proc/self/exe: "
                  << ec.message() << ") to start phasespace-serve beside it\n";
        return exit_code::failure;
    }
    const std::filesystem::path dir = self.parent_path();
    const std::filesystem::path candidates[] = {
        dir / "phasespace-serve", dir / ".." / "libexec" / "phasespace" / "phasespace-serve"};
    int reason = ENOENT;
    for (const std::filesystem::path& p : candidates) {
        ::execv(p.c_str(), argv);
        if (errno != ENOENT) reason = errno;  // found but not runnable: say why
    }
    std::cerr << "phasespace: error: " << argv[1] << " runs in phasespace-serve, which cannot be "
              << "started from " << candidates[0].string() << " or "
              << candidates[1].lexically_normal().string() << ": " << std::strerror(reason) << "\n";
    return exit_code::failure;
}

}  // namespace phasespace::app
