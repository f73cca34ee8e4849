// libFuzzer target: bytes -> scene parser (see check_scene_text).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    phasespace::fuzz::check_scene_text(std::string_view(reinterpret_cast<const char*>(data), size));
    return 0;
}
