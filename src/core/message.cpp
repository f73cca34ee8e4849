#include "core/message.h"

#include <algorithm>
#include <mutex>

namespace phasespace::core {
namespace {

std::mutex g_request_mutex;
std::string g_request;  ///< guarded by g_request_mutex

}  // namespace

void name_request(std::string what) {
    const std::lock_guard lock(g_request_mutex);
    g_request = std::move(what);
}

std::string named_request() {
    const std::lock_guard lock(g_request_mutex);
    return g_request;
}

std::string bounded_line(std::string_view text) {
    constexpr std::size_t kLongestRun = 256, kKept = 96, kLongestLine = 4096;
    const auto blank_of = [](char c) {
        return static_cast<unsigned char>(c) < 0x20 || c == 0x7f ? ' ' : c;
    };
    std::string out;
    std::size_t at = 0;
    while (at < text.size() && out.size() < kLongestLine) {
        std::size_t end = at;
        while (end < text.size() && blank_of(text[end]) != ' ') ++end;
        if (end - at > kLongestRun) {
            out.append(text.substr(at, kKept));
            out += "... (" + std::to_string(end - at) + " characters)";
        } else {
            std::transform(text.begin() + static_cast<std::ptrdiff_t>(at),
                           text.begin() + static_cast<std::ptrdiff_t>(end), std::back_inserter(out),
                           blank_of);
        }
        if (end < text.size()) out += ' ';
        at = end + 1;
    }
    if (out.size() > kLongestLine) out.resize(kLongestLine), out += "...";
    return out;
}

}  // namespace phasespace::core
