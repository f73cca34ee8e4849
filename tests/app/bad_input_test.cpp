// The bad-input corpus (tests/data/bad/cases.txt): every case is run as a user runs it and
// must end with its documented exit code and one error line naming the problem, without a
// crash and without leaving anything in the output folder.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "fault_util.h"

namespace phasespace {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::filesystem::path kBad = std::filesystem::path(PHASESPACE_SOURCE_DIR) / "tests/data/bad";

struct BadCase {
    std::string name;
    int exit_code = 0;
    std::string message;  ///< with {bad} and {out}
    std::string args;     ///< with {bad} and {out}
};

/// How gtest (and so ctest's listing) shows a case: its arguments.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.args; }

std::string trim(const std::string& s) {
    const std::size_t a = s.find_first_not_of(" \t");
    if (a == std::string::npos) return "";
    return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

/// The cases of cases.txt; a malformed line becomes a case that fails, naming the line.
std::vector<BadCase> load_cases() {
    std::vector<BadCase> out;
    std::ifstream in(kBad / "cases.txt");
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        if (trim(line).empty() || trim(line)[0] == '#') continue;
        std::vector<std::string> cols;
        std::stringstream ss(line);
        for (std::string col; std::getline(ss, col, '|');) cols.push_back(trim(col));
        BadCase c;
        if (cols.size() != 4) {
            c.name = "malformed_line_" + std::to_string(number);
            c.message = "cases.txt:" + std::to_string(number) + " needs 4 columns";
        } else {
            c = {cols[0], std::stoi(cols[1]), cols[2], cols[3]};
        }
        out.push_back(c);
    }
    if (out.empty()) out.push_back({"no_cases", 0, "cases.txt is missing or empty", ""});
    return out;
}

std::string expand(std::string text, const std::filesystem::path& out) {
    for (const auto& [key, value] :
         {std::pair<std::string, std::string>{"{bad}", kBad.string()}, {"{out}", out.string()}}) {
        for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at)) {
            text.replace(at, key.size(), value);
            at += value.size();
        }
    }
    return text;
}

std::vector<std::string> split_args(const std::string& args) {
    std::vector<std::string> out;
    std::stringstream ss(args);
    for (std::string a; ss >> a;) out.push_back(a);
    return out;
}

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, FailsWithItsCodeAndOneLineNamingTheProblemAndLeavesNothing) {
    const BadCase& c = GetParam();
    ASSERT_FALSE(c.args.empty()) << c.message;
    const auto dir = test::scratch_dir("bad-input/" + c.name);
    const auto out = dir / "out";
    std::filesystem::create_directories(out);
    const std::vector<std::string> corpus_before = test::all_files(kBad);

    const test::Outcome r = test::run_to_end(split_args(expand(c.args, out)), out, dir / "logs");

    ASSERT_FALSE(r.signalled) << "killed by signal " << r.signal << "\n" << r.err;
    EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
    EXPECT_EQ(test::line_count(r.err), 1) << r.err;
    EXPECT_THAT(r.err, StartsWith("phasespace: "));
    EXPECT_THAT(r.err, HasSubstr(expand(c.message, out)));
    for (const char ch : r.err.substr(0, r.err.size() - 1)) {
        EXPECT_GE(static_cast<unsigned char>(ch), 0x20) << "a control character in " << r.err;
    }
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(test::all_files(out), std::vector<std::string>{}) << "left in the output folder";
    EXPECT_EQ(test::all_files(kBad), corpus_before) << "left beside the inputs";
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(load_cases()),
                         [](const ::testing::TestParamInfo<BadCase>& param) {
                             return param.param.name;
                         });

TEST(BadInputCorpus, EveryFileOfTheCorpusIsUsedByACase) {
    std::string all;
    for (const BadCase& c : load_cases()) all += c.args + "\n";
    for (const char* folder : {"scenes", "png"}) {
        for (const auto& e : std::filesystem::directory_iterator(kBad / folder)) {
            if (e.path().extension() == ".py") continue;
            const std::string name = std::string(folder) + "/" + e.path().filename().string();
            EXPECT_THAT(all, HasSubstr("{bad}/" + name)) << name << " has no case in cases.txt";
        }
    }
}

}  // namespace
}  // namespace phasespace
