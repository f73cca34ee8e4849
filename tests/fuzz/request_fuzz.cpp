// libFuzzer target: bytes -> the request checks of `phasespace serve` (see check_request).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "request_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    phasespace::fuzz::check_request(std::string_view(reinterpret_cast<const char*>(data), size));
    return 0;
}
