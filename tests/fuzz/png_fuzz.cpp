// libFuzzer target: bytes -> PNG reader (see check_png).
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    phasespace::fuzz::check_png(std::span(reinterpret_cast<const std::byte*>(data), size));
    return 0;
}
