#pragma once
// Force-law expressions of t, q, v and named parameters: a small parser to an expression tree,
// its symbolic derivatives, its evaluation, and a canonical fully parenthesised text (what bounds
// the size of a law's compiled column programs, sim/column_program.h, and what the fuzz target
// parses back). Laws are evaluated by the tree evaluator and column programs alone: no muParser
// (the text keeps muParser's reading, `log` as `ln`; the function keeps its name from when
// muParser compiled it). The grammar, loosest binding first:
//   sum     = product (('+' | '-') product)*
//   product = unary (('*' | '/') unary)*
//   unary   = ('-' | '+') unary | power
//   power   = atom ('^' unary)?            (right-associative: 2^3^2 = 2^9, -q^2 = -(q^2))
//   atom    = number | name | name '(' sum ')' | '(' sum ')'
// Functions: sin cos tan asin acos atan sinh cosh tanh exp log (natural; ln too) sqrt abs sign.
// Constants: pi.

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace phasespace::sim {

/// The most characters an expression may have.
inline constexpr std::size_t kMaxExpressionLength = 1000;

/// An expression that does not parse: `column` is 1-based inside the expression text, the
/// message one line without the place (callers add where the expression came from).
class ExpressionError : public InvalidInput {
  public:
    ExpressionError(std::size_t col, const std::string& message)
        : InvalidInput("column " + std::to_string(col) + " of the expression: " + message),
          column(col),
          detail(message) {}
    std::size_t column;
    std::string detail;
};

/// One node of an expression tree.
struct Expr {
    enum class Op { number, variable, add, sub, mul, div, pow, neg, call };
    Op op = Op::number;
    double value = 0;      ///< number
    std::size_t slot = 0;  ///< variable: index into the variable names the parse was given
    std::string name;      ///< variable or function name
    std::shared_ptr<const Expr> a, b;
};
using ExprPtr = std::shared_ptr<const Expr>;

/// Parses `text` over the variables `names` (their index is Expr::slot). Throws ExpressionError
/// for syntax errors, unknown names (listing the allowed ones) and text over
/// `max_length` characters (kMaxExpressionLength for what a user writes; muparser_text's longer
/// fully parenthesised form parses back with a larger one).
ExprPtr parse_expression(std::string_view text, std::span<const std::string> names,
                         std::size_t max_length = kMaxExpressionLength);

/// The derivative of `e` with respect to variable `slot`, simplified (0 and 1 folded).
ExprPtr differentiate(const ExprPtr& e, std::size_t slot);

/// The value of `e` with variable i = vars[i].
double evaluate(const Expr& e, std::span<const double> vars);

/// A function of the grammar as evaluate() applies it (sin, cos, exp: sim/elementary.h's; the
/// others libm's); nullptr for an unknown name.
using UnaryFunction = double (*)(double);
UnaryFunction function_of(std::string_view name);

/// The exponent of x^b that evaluate() computes by repeated multiplication (int_power): b a
/// number (or its negation) that is an integer of magnitude at most kMaxIntPower.
inline constexpr int kMaxIntPower = 64;
bool integer_exponent(const Expr& b, int* n);

/// x^n by binary powering (x, x^2, x^4, ... multiplied in from the lowest bit; 1/x^|n| for
/// n < 0), as evaluate() and the column programs compute an integer power.
double int_power(double x, int n);

/// Whether `e` reads variable `slot`.
bool depends_on(const Expr& e, std::size_t slot);

/// Fully parenthesised text that parse_expression() reads back with the same meaning (numbers
/// round-trip, `log` written `ln`).
std::string muparser_text(const Expr& e);

}  // namespace phasespace::sim
