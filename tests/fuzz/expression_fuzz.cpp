// libFuzzer target: bytes -> force-law expression parser and its column programs (see check_expression).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    phasespace::fuzz::check_expression(std::string_view(reinterpret_cast<const char*>(data), size));
    return 0;
}
