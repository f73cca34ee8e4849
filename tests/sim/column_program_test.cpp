// Column programs (sim/column_program.h) against the tree evaluator: random expressions and
// their derivatives at random points give the same bits (or both NaN), whatever the block
// length; integer powers are the tree's repeated multiplications.

#include "sim/column_program.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "sim/expression.h"

namespace phasespace::sim {
namespace {

const std::vector<std::string> kVars = {"t", "q", "v", "m", "k", "c", "beta", "Omega"};
constexpr std::size_t kT = 0;

/// A random expression text of the grammar (every operator, function and power form).
std::string random_expression(std::mt19937_64& rng, int depth) {
    auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
    if (depth <= 0 || pick(4) == 0) {
        switch (pick(3)) {
            case 0:
                return kVars[static_cast<std::size_t>(pick(static_cast<int>(kVars.size())))];
            case 1:
                return std::to_string(pick(7));
            default:
                return std::to_string(pick(1000) / 100.0);
        }
    }
    static const char* const functions[] = {"sin",  "cos",  "tan", "asin", "acos", "atan", "sinh",
                                            "cosh", "tanh", "exp", "log",  "sqrt", "abs",  "sign"};
    const std::string a = random_expression(rng, depth - 1);
    switch (pick(9)) {
        case 0:
            return "(" + a + " + " + random_expression(rng, depth - 1) + ")";
        case 1:
            return "(" + a + " - " + random_expression(rng, depth - 1) + ")";
        case 2:
            return a + "*" + random_expression(rng, depth - 1);
        case 3:
            return "(" + a + ")/(" + random_expression(rng, depth - 1) + ")";
        case 4:
            return "(" + a + ")^" + std::to_string(pick(9) - 3);  // integer powers, negative too
        case 5:
            return "(" + a + ")^(" + random_expression(rng, depth - 1) + ")";
        case 6:
            return "-(" + a + ")";
        default:
            return std::string(functions[pick(14)]) + "(" + a + ")";
    }
}

bool same_bits(double a, double b) {
    return (std::isnan(a) && std::isnan(b)) ||
           std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

/// The program of e against the tree at n random points (t one value per call).
void expect_program_equals_tree(const ExprPtr& e, std::mt19937_64& rng, std::size_t n,
                                const std::string& text) {
    const ColumnProgram program(e, kVars.size(), kT);
    std::uniform_real_distribution<double> u(-3, 3);
    std::vector<std::vector<double>> columns(kVars.size(), std::vector<double>(n));
    for (auto& col : columns)
        for (double& x : col) x = u(rng);
    const double t = u(rng);
    std::vector<const double*> ptr;
    for (auto& col : columns) ptr.push_back(col.data());
    std::vector<double> scratch(program.scratch_size()), out(n), scaled(n), scale(n);
    program.run(ptr, t, n, scratch.data(), out.data());
    for (double& w : scale) w = u(rng);
    program.run(ptr, t, n, scratch.data(), scaled.data(), scale.data());
    for (std::size_t i = 0; i < n; ++i) {
        std::vector<double> x(kVars.size());
        for (std::size_t s = 0; s < kVars.size(); ++s) x[s] = columns[s][i];
        x[kT] = t;
        const double tree = evaluate(*e, x);
        ASSERT_TRUE(same_bits(out[i], tree))
            << text << " at lane " << i << ": " << out[i] << " vs " << tree;
        // a scaled run (the accelerations f / m as f times 1/m) in the last instruction's pass
        ASSERT_TRUE(same_bits(scaled[i], tree * scale[i]))
            << text << " scaled at lane " << i << ": " << scaled[i] << " vs " << tree * scale[i];
    }
}

TEST(ColumnProgram, RandomExpressionsAndDerivativesEqualTheTreeBitForBit) {
    std::mt19937_64 rng(2026);
    for (int trial = 0; trial < 300; ++trial) {
        const std::string text = random_expression(rng, 1 + trial % 5);
        const ExprPtr e = parse_expression(text, kVars);
        const std::size_t n =
            trial % 3 == 0 ? kColumnBlock : 1 + static_cast<std::size_t>(trial) % 97;
        expect_program_equals_tree(e, rng, n, text);
        expect_program_equals_tree(differentiate(e, 1), rng, n, "d/dq " + text);
        expect_program_equals_tree(differentiate(e, 2), rng, n, "d/dv " + text);
    }
}

TEST(ColumnProgram, ScalarsOfTimeAndConstantsAreFoldedOutOfTheColumns) {
    // 0.3*cos(1.2*t) (a scalar of t) and 2^3 (a constant) take no instruction of their own
    const ExprPtr e = parse_expression("-k*q + 0.3*cos(1.2*t) + 2^3", kVars);
    const ColumnProgram p(e, kVars.size(), kT);
    // the scalar of t minus k * q (the negation absorbed, the product fused into the
    // difference), + 8
    EXPECT_EQ(p.size(), 2u);
    std::mt19937_64 rng(3);
    expect_program_equals_tree(e, rng, 50, "scalars");
    // an expression of t alone, and a lone variable, still fill the output
    expect_program_equals_tree(parse_expression("sin(t) + 1", kVars), rng, 7, "t alone");
    expect_program_equals_tree(parse_expression("q", kVars), rng, 7, "q");
}

TEST(ColumnProgram, ANegationNoOperationAbsorbsIsWrittenByTheInstructionBefore) {
    // -k*q - c*v: (-k)*q then minus c*v would need -(k*q) as a value: the product's own pass
    // writes it negated (3 instructions, not 4 with a negation pass), and the difference of the
    // two products is one instruction -(k*q) - c*v
    const ExprPtr e = parse_expression("-k*q - c*v", kVars);
    EXPECT_EQ(ColumnProgram(e, kVars.size(), kT).size(), 1u);
    std::mt19937_64 rng(5);
    expect_program_equals_tree(e, rng, 40, "-k*q - c*v");
    // a negated result, and a negated constant operand
    for (const char* text : {"-(q*v)", "-(q - v) - -(k*q)", "(-2)^q", "sin(-(q*v))"})
        expect_program_equals_tree(parse_expression(text, kVars), rng, 40, text);
}

TEST(ColumnProgram, NegationsAreAbsorbedWithTheSignsOfZeros) {
    // every sign pattern of + - * / and odd and even powers, at signed zeros and ordinary values
    const char* texts[] = {
        "-q + v", "q + -v", "-q + -v", "-q - v",    "q - -v", "-q - -v",           "-q*v",
        "-q/-v",  "(-q)^3", "(-q)^2",  "-(q + -v)", "-(-q)",  "sin(-q) - -(-v*k)", "-(q^-3)",
        "(-q)^-1"};
    const std::vector<double> values = {0.0, -0.0, 1.5, -2.25};
    for (const char* text : texts) {
        const ExprPtr e = parse_expression(text, kVars);
        const ColumnProgram p(e, kVars.size(), kT);
        std::vector<std::vector<double>> columns(kVars.size());
        for (double a : values)
            for (double b : values)
                for (auto& col : columns) col.push_back(&col == &columns[1] ? a : b);
        const std::size_t n = columns[1].size();
        std::vector<const double*> ptr;
        for (auto& col : columns) ptr.push_back(col.data());
        std::vector<double> scratch(p.scratch_size()), out(n);
        p.run(ptr, 0.5, n, scratch.data(), out.data());
        for (std::size_t i = 0; i < n; ++i) {
            std::vector<double> x(kVars.size());
            for (std::size_t s = 0; s < kVars.size(); ++s) x[s] = columns[s][i];
            x[kT] = 0.5;
            EXPECT_TRUE(same_bits(out[i], evaluate(*e, x)))
                << text << " at q = " << x[1] << ", v = " << x[2];
        }
    }
}

TEST(ColumnProgram, SumsOfProductsAreOneInstructionWithTheSameBits) {
    // a +- b*c and +-(a*d) +- b*c in one pass each: the presets' formulas written out
    const struct {
        const char* text;
        std::size_t size;
    } cases[] = {
        {"-k*q - c*v - beta*q^3", 3},       // -(k*q) - c*v; q^3; that - beta*q^3
        {"mu*(1 - q^2)*v - k*q - c*v", 4},  // 1 - q*q; mu*that; that*v - k*q; that - c*v
        {"k - (q*v)^2", 2},                 // q*v; k - that*that (a square of a register)
        {"q + v*k", 1},
        {"q - 2*v", 1},     // a constant factor
        {"2 + q*v", 1},     // a constant term
        {"q*v + k*c", 1},   // both terms products
        {"-(q*v) + k", 1},  // a product first, no product second: the add writes the sum
        {"-(q + v*k)", 1},  // negated in the pass
        {"sin(q) - k*q*v", 3},
    };
    const std::vector<std::string> vars = {"t", "q", "v", "m", "k", "c", "beta", "mu"};
    std::mt19937_64 rng(6);
    for (const auto& c : cases) {
        const ExprPtr e = parse_expression(c.text, vars);
        EXPECT_EQ(ColumnProgram(e, vars.size(), kT).size(), c.size) << c.text;
        expect_program_equals_tree(e, rng, 77, c.text);
        expect_program_equals_tree(e, rng, kColumnBlock, c.text);
    }
}

TEST(ColumnProgram, UniformParameterColumnsReadAsOneValueGiveTheSameBits) {
    // the evaluator marks a parameter whose column holds one value (as a whole ensemble's k):
    // random expressions, and the cases where every operand of an operation is such a value
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-3, 3);
    std::vector<std::string> texts = {"sqrt(abs(k/m))*q", "-(k*c) + q",  "k",
                                      "sin(k)*q - c*v",   "(k*c)^3 + v", "-k - c*beta*q"};
    for (int trial = 0; trial < 200; ++trial)
        texts.push_back(random_expression(rng, 1 + trial % 5));
    for (const std::string& text : texts) {
        const ExprPtr e = parse_expression(text, kVars);
        const ColumnProgram program(e, kVars.size(), kT);
        const std::size_t n = 1 + rng() % kColumnBlock;
        std::vector<std::vector<double>> columns(kVars.size(), std::vector<double>(n));
        bool uniform[8] = {false, false, false, true, true, true, true, true};
        for (std::size_t s = 0; s < kVars.size(); ++s) {
            const double one = u(rng);
            for (double& x : columns[s]) x = uniform[s] ? one : u(rng);
        }
        std::vector<const double*> ptr;
        for (auto& col : columns) ptr.push_back(col.data());
        std::vector<double> scratch(program.scratch_size()), out(n), scale(n), scaled(n);
        // a uniform scale (1/m of a uniform m) every other trial
        const bool uniform_scale = rng() % 2 == 0;
        const double one_scale = u(rng);
        for (double& w : scale) w = uniform_scale ? one_scale : u(rng);
        program.run(ptr, 0.25, n, scratch.data(), out.data(), nullptr, uniform);
        program.run(ptr, 0.25, n, scratch.data(), scaled.data(), scale.data(), uniform,
                    uniform_scale);
        for (std::size_t i = 0; i < n; ++i) {
            std::vector<double> x(kVars.size());
            for (std::size_t s = 0; s < kVars.size(); ++s) x[s] = columns[s][i];
            x[kT] = 0.25;
            const double tree = evaluate(*e, x);
            ASSERT_TRUE(same_bits(out[i], tree)) << text << " at lane " << i;
            ASSERT_TRUE(same_bits(scaled[i], tree * scale[i])) << text << " scaled, lane " << i;
        }
    }
}

TEST(ColumnProgram, DeepExpressionsReuseRegisters) {
    std::string text = "q";
    for (int i = 0; i < 40; ++i) text = "(" + text + " + v*" + std::to_string(i) + ")";
    const ExprPtr e = parse_expression(text, kVars);
    const ColumnProgram p(e, kVars.size(), kT);
    EXPECT_LE(p.registers(), 2u);
    std::mt19937_64 rng(4);
    expect_program_equals_tree(e, rng, kColumnBlock, "deep");
}

TEST(ColumnProgram, IntegerPowersAreRepeatedMultiplications) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-4, 4);
    for (int i = 0; i < 1000; ++i) {
        const double x = u(rng);
        EXPECT_EQ(int_power(x, 0), 1.0);
        EXPECT_EQ(int_power(x, 1), x);
        EXPECT_EQ(int_power(x, 2), x * x);
        EXPECT_EQ(int_power(x, 3), x * (x * x));
        EXPECT_EQ(int_power(x, 5), x * ((x * x) * (x * x)));
        EXPECT_EQ(int_power(x, -2), 1 / (x * x));
        // four roundings, the squares' errors doubled: within 8e-16 relative of libm's pow
        EXPECT_NEAR(int_power(x, 7), std::pow(x, 7), 8e-16 * std::fabs(std::pow(x, 7)));
    }
    int n = 0;
    EXPECT_TRUE(integer_exponent(*parse_expression("3", kVars), &n));
    EXPECT_EQ(n, 3);
    EXPECT_TRUE(integer_exponent(*parse_expression("-2", kVars), &n));
    EXPECT_EQ(n, -2);
    EXPECT_FALSE(integer_exponent(*parse_expression("2.5", kVars), &n));
    EXPECT_FALSE(integer_exponent(*parse_expression("65", kVars), &n));
    EXPECT_FALSE(integer_exponent(*parse_expression("q", kVars), &n));
}

}  // namespace
}  // namespace phasespace::sim
