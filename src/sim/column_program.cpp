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

/// An operand read lane by lane: a column, or one value for every lane.
struct Column {
    const double* x;
    double operator[](std::size_t i) const { return x[i]; }
};
struct Value {
    double x;
    double operator[](std::size_t) const { return x; }
};

/// y[i] = f(a[i], b[i]) (times w[i] when Scaled) over n lanes, a or b or both one value.
template <bool Scaled, class F, class W>
void binary_pass(Source a, Source b, double* y, std::size_t n, F f, W w) {
    auto out = [&](std::size_t i, double value) {
        if constexpr (Scaled) {
            y[i] = value * w[i];
        } else {
            y[i] = value;
        }
    };
    if (a.column != nullptr && b.column != nullptr) {
        const double *x = a.column, *z = b.column;
        for (std::size_t i = 0; i < n; ++i) out(i, f(x[i], z[i]));
    } else if (a.column != nullptr) {
        const double* x = a.column;
        const double s = b.value;
        for (std::size_t i = 0; i < n; ++i) out(i, f(x[i], s));
    } else if (b.column != nullptr) {
        const double* z = b.column;
        const double s = a.value;
        for (std::size_t i = 0; i < n; ++i) out(i, f(s, z[i]));
    } else {
        // two uniform columns (ColumnProgram::run's `uniform`)
        const double s = a.value, r = b.value;
        for (std::size_t i = 0; i < n; ++i) out(i, f(s, r));
    }
}

/// k(Column) or k(Value) for s.
template <class K>
void with_source(Source s, const K& k) {
    if (s.column != nullptr) {
        k(Column{s.column});
    } else {
        k(Value{s.value});
    }
}

/// binary_pass() of f or, `negate`, of -f; scaled by w[i] when w is given.
template <class F>
void binary(Source a, Source b, double* y, std::size_t n, F f, bool negate, const Source* w) {
    auto minus = [&](double x, double z) { return -f(x, z); };
    auto pass = [&](auto g) {
        if (w == nullptr) return binary_pass<false>(a, b, y, n, g, Value{1});
        with_source(*w, [&](auto scale) { binary_pass<true>(a, b, y, n, g, scale); });
    };
    if (negate) {
        pass(minus);
    } else {
        pass(f);
    }
}

/// The product x[i] * y[i], or minus it (Negated).
template <class X, class Y, bool Negated>
struct Product {
    X x;
    Y y;
    double operator[](std::size_t i) const {
        const double p = x[i] * y[i];
        if constexpr (Negated) {
            return -p;
        } else {
            return p;
        }
    }
};

/// k(operand) for a fused instruction's first term: a, or +-(a * d) when `product`.
template <class K>
void with_term(Source a, Source d, bool product, bool negated, const K& k) {
    if (!product) return with_source(a, k);
    with_source(a, [&](auto x) {
        with_source(d, [&](auto y) {
            using X = decltype(x);
            using Y = decltype(y);
            if (negated) {
                k(Product<X, Y, true>{x, y});
            } else {
                k(Product<X, Y, false>{x, y});
            }
        });
    });
}

/// y[i] = f(a[i], b[i] * c[i]) (or minus it, `negate`; times w[i] when w is given) over n
/// lanes, a[i] the product +-(a[i] * d[i]) when a_product; each operand a column or one value.
template <class F>
void fused(Source a, Source d, bool a_product, bool a_negated, Source b, Source c, double* y,
           std::size_t n, F f, bool negate, const Source* w) {
    with_term(a, d, a_product, a_negated, [&](auto x) {
        with_source(b, [&](auto u) {
            with_source(c, [&](auto z) {
                auto pass = [&](auto out) {
                    for (std::size_t i = 0; i < n; ++i) out(i, f(x[i], u[i] * z[i]));
                };
                if (w != nullptr) {
                    with_source(*w, [&](auto scale) {
                        if (negate) {
                            pass([&](std::size_t i, double r) { y[i] = -r * scale[i]; });
                        } else {
                            pass([&](std::size_t i, double r) { y[i] = r * scale[i]; });
                        }
                    });
                } else if (negate) {
                    pass([&](std::size_t i, double r) { y[i] = -r; });
                } else {
                    pass([&](std::size_t i, double r) { y[i] = r; });
                }
            });
        });
    });
}

}  // namespace

ColumnProgram::ColumnProgram(ExprPtr e, std::size_t n_vars, std::size_t t_slot)
    : tree_(std::move(e)), n_vars_(n_vars), t_slot_(t_slot) {
    std::vector<bool> busy;
    result_ = plain(compile(*tree_, busy), busy);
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

ColumnProgram::Operand ColumnProgram::plain(Operand o, std::vector<bool>& busy) {
    if (!o.negated) return o;
    o.negated = false;
    if (o.kind == Kind::constant) {
        constants_.push_back(-constants_[o.index]);  // exact
        return {Kind::constant, static_cast<std::uint32_t>(constants_.size() - 1), false};
    }
    if (o.kind == Kind::reg) {
        // a register holds one node's value, read once, here: an arithmetic instruction that
        // wrote it writes it negated instead, in its own pass
        for (auto in = code_.rbegin(); in != code_.rend(); ++in) {
            if (in->dst != o.index) continue;
            if (in->code == Code::add || in->code == Code::sub || in->code == Code::mul ||
                in->code == Code::div || in->code == Code::pow || in->code == Code::add_mul ||
                in->code == Code::sub_mul) {
                in->negate = !in->negate;
                return o;
            }
            break;
        }
    }
    Instruction in;
    in.code = Code::neg;
    in.a = o;
    if (o.kind == Kind::reg) busy[o.index] = false;
    in.dst = allocate(busy);
    code_.push_back(in);
    return {Kind::reg, in.dst, false};
}

ColumnProgram::Operand ColumnProgram::compile(const Expr& e, std::vector<bool>& busy) {
    if (!reads_columns(e, t_slot_)) {
        if (depends_on(e, t_slot_)) {
            t_scalars_.push_back(&e);
            return {Kind::t_scalar, static_cast<std::uint32_t>(t_scalars_.size() - 1), false};
        }
        // constants: the tree's own value (its evaluation reads no variable)
        const std::vector<double> none(n_vars_, 0.0);
        constants_.push_back(evaluate(e, none));
        return {Kind::constant, static_cast<std::uint32_t>(constants_.size() - 1), false};
    }
    if (e.op == Op::variable) return {Kind::column, static_cast<std::uint32_t>(e.slot), false};
    if (e.op == Op::neg) {
        Operand o = compile(*e.a, busy);
        o.negated = !o.negated;
        return o;
    }
    Instruction in;
    bool negated = false;  // the instruction computes minus the node's value
    switch (e.op) {
        case Op::add:
        case Op::sub: {
            in.a = compile(*e.a, busy);
            in.b = compile(*e.b, busy);
            const bool add = e.op == Op::add;
            // exact rewrites (IEEE: x - y = x + (-y)); the cases that would flip the sign of a
            // zero sum (-(a + b) for (-a) + (-b)) take a's negation as an instruction
            if (add ? in.a.negated && in.b.negated : in.a.negated && !in.b.negated)
                in.a = plain(in.a, busy);
            const bool na = in.a.negated, nb = in.b.negated;
            in.a.negated = in.b.negated = false;
            if (add) {
                in.code = nb ? Code::sub : Code::add;                // a + (-b) = a - b
                if (na) in.code = Code::sub, std::swap(in.a, in.b);  // (-a) + b = b - a
            } else {
                in.code = nb ? Code::add : Code::sub;                // a - (-b) = a + b
                if (na) in.code = Code::sub, std::swap(in.a, in.b);  // (-a) - (-b) = b - a
            }
            break;
        }
        case Op::mul:
        case Op::div:
            in.code = e.op == Op::mul ? Code::mul : Code::div;
            in.a = compile(*e.a, busy);
            in.b = compile(*e.b, busy);
            negated = in.a.negated != in.b.negated;  // the sign of a product or quotient
            in.a.negated = in.b.negated = false;
            break;
        case Op::pow:
            if (integer_exponent(*e.b, &in.exponent) && in.exponent == 2) {
                // x^2 is int_power's one product x * x: a mul, which a sum can take in
                // (1 - q^2 is one instruction); (-x)^2 = x^2 as the product's signs cancel
                in.code = Code::mul;
                in.a = compile(*e.a, busy);
                in.b = in.a;
                in.a.negated = in.b.negated = false;
            } else if (integer_exponent(*e.b, &in.exponent)) {
                in.code = Code::pow_int;
                in.a = compile(*e.a, busy);
                // (-x)^n = x^n or -(x^n): every product and 1/r is sign-symmetric
                negated = in.a.negated && in.exponent % 2 != 0;
                in.a.negated = false;
            } else {
                in.code = Code::pow;
                in.a = plain(compile(*e.a, busy), busy);
                in.b = plain(compile(*e.b, busy), busy);
            }
            break;
        case Op::call:
            in.code = Code::call;
            in.fn = function_of(e.name);
            in.column = e.name == "sin"   ? Column::sin
                        : e.name == "cos" ? Column::cos
                        : e.name == "exp" ? Column::exp
                                          : Column::none;
            in.a = plain(compile(*e.a, busy), busy);
            break;
        case Op::number:
        case Op::variable:
        case Op::neg:
            break;
    }
    const bool binary_op = in.code != Code::call && in.code != Code::pow_int;
    // the operands' registers are free once read (an instruction may write over its operand)
    if (in.a.kind == Kind::reg) busy[in.a.index] = false;
    if (binary_op && in.b.kind == Kind::reg) busy[in.b.index] = false;
    // a +- b where b is the product the last instruction wrote (read here alone: a tree): one
    // instruction a +- x * z (its factors' registers are not written in between)
    if ((in.code == Code::add || in.code == Code::sub) && in.b.kind == Kind::reg &&
        !code_.empty() && code_.back().code == Code::mul && !code_.back().negate &&
        code_.back().dst == in.b.index && !(in.a.kind == Kind::reg && in.a.index == in.b.index)) {
        const Instruction product = code_.back();
        code_.pop_back();
        in.code = in.code == Code::add ? Code::add_mul : Code::sub_mul;
        in.b = product.a;
        in.c = product.b;
        // and a, when it is the product written just before: +-(x * z) +- b * c
        if (in.a.kind == Kind::reg && !code_.empty() && code_.back().code == Code::mul &&
            code_.back().dst == in.a.index) {
            const Instruction first = code_.back();
            code_.pop_back();
            in.a = first.a;
            in.d = first.b;
            in.a_product = true;
            in.a_negated = first.negate;
        }
    }
    in.dst = allocate(busy);
    code_.push_back(in);
    return {Kind::reg, in.dst, negated};
}

void ColumnProgram::run(std::span<const double* const> columns, double t, std::size_t n,
                        double* scratch, double* out, const double* scale, const bool* uniform,
                        bool uniform_scale) const {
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
                if (uniform != nullptr && uniform[o.index]) return {nullptr, columns[o.index][0]};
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
        if (scale != nullptr)
            for (std::size_t i = 0; i < n; ++i) out[i] = out[i] * scale[i];
        return;
    }
    double uniform_column[kColumnBlock];  // a unary operation's uniform operand, n times
    for (const Instruction& in : code_) {
        const bool last = in.dst == UINT32_MAX;
        double* y = last ? out : scratch + in.dst * kColumnBlock;
        Source a = source(in.a);
        const bool unary =
            in.code == Code::neg || in.code == Code::pow_int || in.code == Code::call;
        if (unary && a.column == nullptr) {
            std::fill_n(uniform_column, n, a.value);
            a.column = uniform_column;
        }
        // the last instruction's pass scales its values, if it is one of add ... pow
        const Source scale_source = scale == nullptr ? Source{}
                                    : uniform_scale  ? Source{nullptr, scale[0]}
                                                     : Source{scale, 0};
        const Source* w = last && scale != nullptr ? &scale_source : nullptr;
        switch (in.code) {
            case Code::add:
                binary(
                    a, source(in.b), y, n, [](double x, double z) { return x + z; }, in.negate, w);
                break;
            case Code::sub:
                binary(
                    a, source(in.b), y, n, [](double x, double z) { return x - z; }, in.negate, w);
                break;
            case Code::mul:
                binary(
                    a, source(in.b), y, n, [](double x, double z) { return x * z; }, in.negate, w);
                break;
            case Code::div:
                binary(
                    a, source(in.b), y, n, [](double x, double z) { return x / z; }, in.negate, w);
                break;
            case Code::pow:
                binary(
                    a, source(in.b), y, n, [](double x, double z) { return std::pow(x, z); },
                    in.negate, w);
                break;
            case Code::add_mul:
                fused(
                    a, in.a_product ? source(in.d) : Source{}, in.a_product, in.a_negated,
                    source(in.b), source(in.c), y, n, [](double x, double p) { return x + p; },
                    in.negate, w);
                break;
            case Code::sub_mul:
                fused(
                    a, in.a_product ? source(in.d) : Source{}, in.a_product, in.a_negated,
                    source(in.b), source(in.c), y, n, [](double x, double p) { return x - p; },
                    in.negate, w);
                break;
            case Code::neg: {
                const double* x = a.column;
                for (std::size_t i = 0; i < n; ++i) y[i] = -x[i];
                break;
            }
            case Code::pow_int: {
                // int_power's steps, a column at a time: r *= b at each set bit, b squared
                const double* x = a.column;
                // the common powers in one pass each, int_power's products in its order
                if (in.exponent == 2) {
                    for (std::size_t i = 0; i < n; ++i) y[i] = x[i] * x[i];
                    break;
                }
                if (in.exponent == 3) {
                    for (std::size_t i = 0; i < n; ++i) y[i] = x[i] * (x[i] * x[i]);
                    break;
                }
                if (in.exponent == 4) {
                    for (std::size_t i = 0; i < n; ++i) {
                        const double x2 = x[i] * x[i];
                        y[i] = x2 * x2;
                    }
                    break;
                }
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
    const Code end = code_.back().code;
    if (scale != nullptr && (end == Code::neg || end == Code::pow_int || end == Code::call))
        for (std::size_t i = 0; i < n; ++i) out[i] = out[i] * scale[i];
}

}  // namespace phasespace::sim
