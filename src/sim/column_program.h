#pragma once
// An expression tree compiled into a column program: a register machine whose every
// instruction (add, mul, sin, an integer power, ...) runs over a block of up to kColumnBlock
// values, so that each is one loop the compiler vectorises. Variables are read from their
// columns in place; subtrees of constants and t alone are scalars, evaluated once per call by
// the tree evaluator; a negation takes no pass of its own where the next operation absorbs it
// exactly ((-a) * b = -(a * b), a + (-b) = a - b, (-x)^2 = x^2, ...) or, where none does, the
// arithmetic instruction that computed the value writes it negated in its own pass; a sum or
// difference whose second term is a product is one instruction (a +- b * c, rounded twice as
// the two it replaces: per instruction the dispatch costs about as much as the pass), its first
// term too when that is a product (+-(a * d) +- b * c). Each value
// goes through the same operations as in sim::evaluate(), so a program's results are the tree's,
// bit for bit (tests/sim/column_program_test.cpp).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sim/expression.h"

namespace phasespace::sim {

/// Values one call of a column program takes at most.
inline constexpr std::size_t kColumnBlock = 256;

class ColumnProgram {
  public:
    /// Compiles `e` over `n_vars` variables; variable `t_slot` is the one scalar variable.
    ColumnProgram(ExprPtr e, std::size_t n_vars, std::size_t t_slot);

    /// Registers (columns of kColumnBlock values) a call needs as scratch.
    std::size_t registers() const { return registers_; }
    /// Doubles of scratch a call needs: the registers and the scalars of t.
    std::size_t scratch_size() const { return registers_ * kColumnBlock + t_scalars_.size(); }
    /// Instructions, for tests and messages.
    std::size_t size() const { return code_.size(); }

    /// out[i] = e at variable columns[s][i] (s != t_slot; columns[t_slot] unused) and t, for
    /// i < n <= kColumnBlock, times scale[i] when `scale` is given (in the last instruction's
    /// pass: the bits of e's value times scale[i]). `scratch` holds scratch_size() values.
    /// `uniform`, when given, marks the variables whose column holds one value n times: they
    /// are read as that one value (fewer loads in a pass; the same bits); `uniform_scale` says
    /// the same of `scale`.
    void run(std::span<const double* const> columns, double t, std::size_t n, double* scratch,
             double* out, const double* scale = nullptr, const bool* uniform = nullptr,
             bool uniform_scale = false) const;

  private:
    enum class Kind : std::uint8_t { column, reg, constant, t_scalar };
    struct Operand {
        Kind kind = Kind::constant;
        std::uint32_t index = 0;  ///< variable slot, register, constant or scalar of t
        /// the value is minus this (a negation the consumer absorbs: a + -b = a - b, ...)
        bool negated = false;
    };
    /// add_mul, sub_mul: a + b * c, a - b * c (a sum whose second term is a product: one
    /// pass, the two roundings of the add and mul instructions it replaces).
    enum class Code : std::uint8_t {
        add,
        sub,
        mul,
        div,
        pow,
        pow_int,
        neg,
        call,
        add_mul,
        sub_mul
    };
    /// Calls with a vectorised column form (sim/elementary.h).
    enum class Column : std::uint8_t { none, sin, cos, exp };
    struct Instruction {
        Code code = Code::add;
        Operand a, b, c;  ///< c: add_mul and sub_mul's second factor
        /// add_mul, sub_mul with a_product: the first term is a * d (minus it, a_negated)
        Operand d;
        bool a_product = false, a_negated = false;
        std::uint32_t dst = 0;  ///< register; the last instruction writes `out`
        int exponent = 0;       ///< pow_int
        bool negate = false;    ///< add ... pow, add_mul, sub_mul: writes minus the value (exact)
        UnaryFunction fn = nullptr;  ///< call
        Column column = Column::none;
    };

    Operand compile(const Expr& e, std::vector<bool>& busy);
    /// o itself, its pending negation emitted as an instruction.
    Operand plain(Operand o, std::vector<bool>& busy);
    std::uint32_t allocate(std::vector<bool>& busy);

    std::vector<Instruction> code_;
    ExprPtr tree_;                        ///< keeps t_scalars_ alive
    std::vector<double> constants_;       ///< scalars known at compile time
    std::vector<const Expr*> t_scalars_;  ///< scalars of t alone, evaluated per call
    std::size_t n_vars_, t_slot_;
    std::size_t registers_ = 0;
    Operand result_;
};

}  // namespace phasespace::sim
