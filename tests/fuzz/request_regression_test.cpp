// The request fuzz target's kept inputs (tests/data/fuzz-regressions/request), replayed through
// its property check.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "request_checks.h"

namespace phasespace::fuzz {
namespace {

TEST(FuzzRegressions, EveryKeptRequestInputIsHandledAsDocumented) {
    const std::filesystem::path dir =
        std::filesystem::path(PHASESPACE_SOURCE_DIR) / "tests/data/fuzz-regressions/request";
    int n = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        SCOPED_TRACE(entry.path().string());
        std::ifstream in(entry.path(), std::ios::binary);
        std::ostringstream s;
        s << in.rdbuf();
        EXPECT_NO_THROW(check_request(s.str()));
        ++n;
    }
    EXPECT_GT(n, 0);
}

}  // namespace
}  // namespace phasespace::fuzz
