#include "sim/column_program.h"

#include <algorithm>
#include <cmath>

#include "sim/elementary.h"

namespace phasespace::sim {
namespace {

using Op = Expr::Op;

/// Whether e reads any variable but t.
bool reads_columns(const Expr& e, std::size_t t_slot) {
    if (e.op == Op::variable) return e.slot != t_slot;
    return (e.a && reads_columns(*e.a, t_slot)) || (e.b && reads_columns(*e.b, t_slot));
}

/// A resolved operand: a column, or one value for every lane.
struct Source {
    const double* column = nullptr;
    double value = 0;
};

/// y[i] = f(a[i], b[i]) over n lanes, a or b possibly one value (not both).
template <class F>
void binary(Source a, Source b, double* y, std::size_t n, F f) {
    if (a.column != nullptr && b.column != nullptr) {
        const double *x = a.column, *z = b.column;
        for (std::size_t i = 0; i < n; ++i) y[i] = f(x[i], z[i]);
    } else if (a.column != nullptr) {
        const double* x = a.column;
        const double s = b.value;
        for (std::size_t i = 0; i < n; ++i) y[i] = f(x[i], s);
    } else {
        const double* z = b.column;
        const double s = a.value;
        for (std::size_t i = 0; i < n; ++i) y[i] = f(s, z[i]);
    }
}

}  // namespace

ColumnProgram::ColumnProgram(ExprPtr e, std::size_t n_vars, std::size_t t_slot)
    : tree_(std::move(e)), n_vars_(n_vars), t_slot_(t_slot) {
    std::vector<bool> busy;
    result_ = compile(*tree_, busy);
    registers_ = busy.size();
    if (!code_.empty() && result_.kind == Kind::reg) {
        // the last instruction computes the result: it writes `out` directly
        code_.back().dst = UINT32_MAX;
    }
}

std::uint32_t ColumnProgram::allocate(std::vector<bool>& busy) {
    for (std::size_t r = 0; r < busy.size(); ++r) {
        if (!busy[r]) {
            busy[r] = true;
            return static_cast<std::uint32_t>(r);
        }
    }
    busy.push_back(true);
    return static_cast<std::uint32_t>(busy.size() - 1);
}

ColumnProgram::Operand ColumnProgram::compile(const Expr& e, std::vector<bool>& busy) {
    if (!reads_columns(e, t_slot_)) {
        if (depends_on(e, t_slot_)) {
            t_scalars_.push_back(&e);
            return {Kind::t_scalar, static_cast<std::uint32_t>(t_scalars_.size() - 1)};
        }
        // constants: the tree's own value (its evaluation reads no variable)
        const std::vector<double> none(n_vars_, 0.0);
        constants_.push_back(evaluate(e, none));
        return {Kind::constant, static_cast<std::uint32_t>(constants_.size() - 1)};
    }
    if (e.op == Op::variable) return {Kind::column, static_cast<std::uint32_t>(e.slot)};
    Instruction in;
    switch (e.op) {
        case Op::add:
            in.code = Code::add;
            break;
        case Op::sub:
            in.code = Code::sub;
            break;
        case Op::mul:
            in.code = Code::mul;
            break;
        case Op::div:
            in.code = Code::div;
            break;
        case Op::pow:
            in.code = integer_exponent(*e.b, &in.exponent) ? Code::pow_int : Code::pow;
            break;
        case Op::neg:
            in.code = Code::neg;
            break;
        case Op::call:
            in.code = Code::call;
            in.fn = function_of(e.name);
            in.column = e.name == "sin"   ? Column::sin
                        : e.name == "cos" ? Column::cos
                        : e.name == "exp" ? Column::exp
                                          : Column::none;
            break;
        case Op::number:
        case Op::variable:
            break;
    }
    in.a = compile(*e.a, busy);
    const bool binary_op =
        in.code != Code::neg && in.code != Code::call && in.code != Code::pow_int;
    if (binary_op) in.b = compile(*e.b, busy);
    // the operands' registers are free once read (an instruction may write over its operand)
    if (in.a.kind == Kind::reg) busy[in.a.index] = false;
    if (binary_op && in.b.kind == Kind::reg) busy[in.b.index] = false;
    in.dst = allocate(busy);
    code_.push_back(in);
    return {Kind::reg, in.dst};
}

void ColumnProgram::run(std::span<const double* const> columns, double t, std::size_t n,
                        double* scratch, double* out) const {
    double* const scalars = scratch + registers_ * kColumnBlock;
    if (!t_scalars_.empty()) {
        std::vector<double> vars(n_vars_, 0.0);
        vars[t_slot_] = t;
        for (std::size_t j = 0; j < t_scalars_.size(); ++j)
            scalars[j] = evaluate(*t_scalars_[j], vars);
    }
    auto source = [&](const Operand& o) -> Source {
        switch (o.kind) {
            case Kind::column:
                return {columns[o.index], 0};
            case Kind::reg:
                return {scratch + o.index * kColumnBlock, 0};
            case Kind::constant:
                return {nullptr, constants_[o.index]};
            case Kind::t_scalar:
                return {nullptr, scalars[o.index]};
        }
        return {};
    };
    if (code_.empty()) {
        const Source s = source(result_);
        for (std::size_t i = 0; i < n; ++i) out[i] = s.column != nullptr ? s.column[i] : s.value;
        return;
    }
    for (const Instruction& in : code_) {
        double* y = in.dst == UINT32_MAX ? out : scratch + in.dst * kColumnBlock;
        const Source a = source(in.a);
        switch (in.code) {
            case Code::add:
                binary(a, source(in.b), y, n, [](double x, double z) { return x + z; });
                break;
            case Code::sub:
                binary(a, source(in.b), y, n, [](double x, double z) { return x - z; });
                break;
            case Code::mul:
                binary(a, source(in.b), y, n, [](double x, double z) { return x * z; });
                break;
            case Code::div:
                binary(a, source(in.b), y, n, [](double x, double z) { return x / z; });
                break;
            case Code::pow:
                binary(a, source(in.b), y, n, [](double x, double z) { return std::pow(x, z); });
                break;
            case Code::neg: {
                const double* x = a.column;
                for (std::size_t i = 0; i < n; ++i) y[i] = -x[i];
                break;
            }
            case Code::pow_int: {
                // int_power's steps, a column at a time: r *= b at each set bit, b squared
                const double* x = a.column;
                unsigned u = static_cast<unsigned>(in.exponent < 0 ? -in.exponent : in.exponent);
                if (u == 0) {
                    std::fill_n(y, n, 1.0);
                    break;
                }
                double b[kColumnBlock];
                std::copy_n(x, n, b);
                bool one = true;
                while (u != 0) {
                    if ((u & 1) != 0) {
                        if (one) {
                            std::copy_n(b, n, y);
                        } else {
                            for (std::size_t i = 0; i < n; ++i) y[i] = y[i] * b[i];
                        }
                        one = false;
                    }
                    u >>= 1;
                    if (u != 0)
                        for (std::size_t i = 0; i < n; ++i) b[i] = b[i] * b[i];
                }
                if (in.exponent < 0)
                    for (std::size_t i = 0; i < n; ++i) y[i] = 1 / y[i];
                break;
            }
            case Code::call: {
                const double* x = a.column;
                switch (in.column) {
                    case Column::sin:
                        sin_columns(x, y, n);
                        break;
                    case Column::cos:
                        cos_columns(x, y, n);
                        break;
                    case Column::exp:
                        exp_columns(x, y, n);
                        break;
                    case Column::none:
                        for (std::size_t i = 0; i < n; ++i) y[i] = in.fn(x[i]);
                        break;
                }
                break;
            }
        }
    }
}

}  // namespace phasespace::sim
