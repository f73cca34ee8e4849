#include "sim/expression.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/text.h"
#include "sim/elementary.h"

namespace phasespace::sim {
namespace {

using Op = Expr::Op;

constexpr std::string_view kFunctions[] = {"sin",  "cos",  "tan", "asin", "acos", "atan", "sinh",
                                           "cosh", "tanh", "exp", "log",  "sqrt", "abs",  "sign"};

/// Nesting deeper than this is refused (the tree is walked recursively).
constexpr int kMaxDepth = 200;

ExprPtr number(double x) {
    auto e = std::make_shared<Expr>();
    e->value = x;
    return e;
}

ExprPtr node(Op op, ExprPtr a, ExprPtr b = nullptr) {
    auto e = std::make_shared<Expr>();
    e->op = op;
    e->a = std::move(a);
    e->b = std::move(b);
    return e;
}

ExprPtr call(std::string f, ExprPtr a) {
    auto e = std::make_shared<Expr>();
    e->op = Op::call;
    e->name = std::move(f);
    e->a = std::move(a);
    return e;
}

bool is_number(const ExprPtr& e, double x) { return e->op == Op::number && e->value == x; }

// Constructors that fold constants and the neutral elements, so that derivatives stay short.
ExprPtr add(ExprPtr a, ExprPtr b) {
    if (is_number(a, 0)) return b;
    if (is_number(b, 0)) return a;
    if (a->op == Op::number && b->op == Op::number) return number(a->value + b->value);
    return node(Op::add, std::move(a), std::move(b));
}
ExprPtr neg(ExprPtr a) {
    if (a->op == Op::number) return number(-a->value);
    if (a->op == Op::neg) return a->a;
    return node(Op::neg, std::move(a));
}
ExprPtr sub(ExprPtr a, ExprPtr b) {
    if (is_number(b, 0)) return a;
    if (is_number(a, 0)) return neg(std::move(b));
    if (a->op == Op::number && b->op == Op::number) return number(a->value - b->value);
    return node(Op::sub, std::move(a), std::move(b));
}
ExprPtr mul(ExprPtr a, ExprPtr b) {
    if (is_number(a, 0) || is_number(b, 0)) return number(0);
    if (is_number(a, 1)) return b;
    if (is_number(b, 1)) return a;
    if (a->op == Op::number && b->op == Op::number) return number(a->value * b->value);
    return node(Op::mul, std::move(a), std::move(b));
}
ExprPtr div(ExprPtr a, ExprPtr b) {
    if (is_number(a, 0)) return number(0);
    if (is_number(b, 1)) return a;
    return node(Op::div, std::move(a), std::move(b));
}
ExprPtr pow(ExprPtr a, ExprPtr b) {
    if (is_number(b, 1)) return a;
    if (is_number(b, 0)) return number(1);
    return node(Op::pow, std::move(a), std::move(b));
}

class Parser {
  public:
    Parser(std::string_view text, std::span<const std::string> names, std::size_t max_length)
        : s_(text), names_(names), max_length_(max_length) {}

    ExprPtr parse() {
        if (s_.size() > max_length_) {
            throw ExpressionError(max_length_ + 1, "the expression has " +
                                                       std::to_string(s_.size()) +
                                                       " characters, over the limit of " +
                                                       std::to_string(max_length_));
        }
        skip();
        if (i_ == s_.size()) fail("the expression is empty");
        ExprPtr e = sum(0);
        skip();
        if (i_ != s_.size()) fail("unexpected '" + std::string(1, s_[i_]) + "'");
        return e;
    }

  private:
    /// One line whatever the expression holds: a control character it quotes is written \xNN.
    [[noreturn]] void fail(const std::string& message) const {
        throw ExpressionError(i_ + 1, one_line(message));
    }
    void skip() {
        while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t')) ++i_;
    }
    bool eat(char c) {
        skip();
        if (i_ < s_.size() && s_[i_] == c) {
            ++i_;
            return true;
        }
        return false;
    }
    void deeper(int depth) const {
        if (depth > kMaxDepth) fail("nested deeper than " + std::to_string(kMaxDepth) + " levels");
    }

    ExprPtr sum(int depth) {
        deeper(depth);
        ExprPtr e = product(depth + 1);
        for (;;) {
            if (eat('+')) {
                e = node(Op::add, e, product(depth + 1));
            } else if (eat('-')) {
                e = node(Op::sub, e, product(depth + 1));
            } else {
                return e;
            }
        }
    }
    ExprPtr product(int depth) {
        ExprPtr e = unary(depth);
        for (;;) {
            if (eat('*')) {
                e = node(Op::mul, e, unary(depth));
            } else if (eat('/')) {
                e = node(Op::div, e, unary(depth));
            } else {
                return e;
            }
        }
    }
    ExprPtr unary(int depth) {
        deeper(depth);
        if (eat('-')) return node(Op::neg, unary(depth + 1));
        if (eat('+')) return unary(depth + 1);
        ExprPtr base = atom(depth + 1);
        if (eat('^')) return node(Op::pow, base, unary(depth + 1));
        return base;
    }
    ExprPtr atom(int depth) {
        skip();
        if (i_ == s_.size()) fail("unexpected end of the expression");
        const char c = s_[i_];
        if (c == '(') {
            ++i_;
            ExprPtr e = sum(depth + 1);
            if (!eat(')')) fail("expected ')'");
            return e;
        }
        if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return literal();
        if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return name(depth);
        fail("unexpected '" + std::string(1, c) + "'");
    }
    ExprPtr literal() {
        const std::size_t start = i_;
        while (i_ < s_.size() &&
               (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.'))
            ++i_;
        if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
            std::size_t j = i_ + 1;
            if (j < s_.size() && (s_[j] == '+' || s_[j] == '-')) ++j;
            if (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j]))) {
                i_ = j;
                while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
            }
        }
        double x = 0;
        const auto [end, ec] = std::from_chars(s_.data() + start, s_.data() + i_, x);
        if (ec != std::errc() || end != s_.data() + i_ || !std::isfinite(x)) {
            i_ = start;
            fail("not a finite number: '" +
                 std::string(s_.substr(start, end - s_.data() - start + 1)) + "'");
        }
        return number(x);
    }
    ExprPtr name(int depth) {
        const std::size_t start = i_;
        while (i_ < s_.size() &&
               (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
            ++i_;
        std::string id(s_.substr(start, i_ - start));
        skip();
        if (i_ < s_.size() && s_[i_] == '(') {
            if (id == "ln") id = "log";  // the name muparser_text writes
            bool known = false;
            for (std::string_view f : kFunctions) known |= f == id;
            if (!known) {
                i_ = start;
                fail("unknown function '" + id + "' (allowed: " + allowed_functions() + ")");
            }
            ++i_;
            ExprPtr arg = sum(depth + 1);
            if (!eat(')')) fail("expected ')' after the argument of " + id);
            return call(id, arg);
        }
        if (id == "pi") return number(std::numbers::pi);
        for (std::size_t k = 0; k < names_.size(); ++k) {
            if (names_[k] == id) {
                auto e = std::make_shared<Expr>();
                e->op = Op::variable;
                e->slot = k;
                e->name = id;
                return e;
            }
        }
        i_ = start;
        fail("unknown name '" + id + "' (allowed: " + allowed_names() + ")");
    }
    std::string allowed_names() const {
        std::string out;
        for (const std::string& n : names_) out += n + ", ";
        return out + "pi";
    }
    static std::string allowed_functions() {
        std::string out;
        for (std::string_view f : kFunctions) out += (out.empty() ? "" : ", ") + std::string(f);
        return out;
    }

    std::string_view s_;
    std::span<const std::string> names_;
    std::size_t max_length_;
    std::size_t i_ = 0;
};

/// The derivative of f(u) with respect to u, at u = `a`.
ExprPtr outer_derivative(const std::string& f, const ExprPtr& a) {
    if (f == "sin") return call("cos", a);
    if (f == "cos") return neg(call("sin", a));
    if (f == "tan") return div(number(1), pow(call("cos", a), number(2)));
    if (f == "asin") return div(number(1), call("sqrt", sub(number(1), pow(a, number(2)))));
    if (f == "acos") return neg(div(number(1), call("sqrt", sub(number(1), pow(a, number(2))))));
    if (f == "atan") return div(number(1), add(number(1), pow(a, number(2))));
    if (f == "sinh") return call("cosh", a);
    if (f == "cosh") return call("sinh", a);
    if (f == "tanh") return sub(number(1), pow(call("tanh", a), number(2)));
    if (f == "exp") return call("exp", a);
    if (f == "log") return div(number(1), a);
    if (f == "sqrt") return div(number(0.5), call("sqrt", a));
    if (f == "abs") return call("sign", a);
    return number(0);  // sign: 0 almost everywhere
}

double sign_of(double x) { return x > 0 ? 1.0 : x < 0 ? -1.0 : 0.0; }

}  // namespace

ExprPtr parse_expression(std::string_view text, std::span<const std::string> names,
                         std::size_t max_length) {
    return Parser(text, names, max_length).parse();
}

ExprPtr differentiate(const ExprPtr& e, std::size_t slot) {
    switch (e->op) {
        case Op::number:
            return number(0);
        case Op::variable:
            return number(e->slot == slot ? 1 : 0);
        case Op::add:
            return add(differentiate(e->a, slot), differentiate(e->b, slot));
        case Op::sub:
            return sub(differentiate(e->a, slot), differentiate(e->b, slot));
        case Op::neg:
            return neg(differentiate(e->a, slot));
        case Op::mul:
            return add(mul(differentiate(e->a, slot), e->b), mul(e->a, differentiate(e->b, slot)));
        case Op::div:
            return div(
                sub(mul(differentiate(e->a, slot), e->b), mul(e->a, differentiate(e->b, slot))),
                pow(e->b, number(2)));
        case Op::pow: {
            const ExprPtr da = differentiate(e->a, slot);
            if (!depends_on(*e->b, slot)) {
                // d(a^b) = b a^(b-1) da
                return mul(mul(e->b, pow(e->a, sub(e->b, number(1)))), da);
            }
            // d(a^b) = a^b (db log a + b da / a)
            const ExprPtr db = differentiate(e->b, slot);
            return mul(e, add(mul(db, call("log", e->a)), div(mul(e->b, da), e->a)));
        }
        case Op::call:
            return mul(outer_derivative(e->name, e->a), differentiate(e->a, slot));
    }
    return number(0);
}

double evaluate(const Expr& e, std::span<const double> vars) {
    switch (e.op) {
        case Op::number:
            return e.value;
        case Op::variable:
            return vars[e.slot];
        case Op::add:
            return evaluate(*e.a, vars) + evaluate(*e.b, vars);
        case Op::sub:
            return evaluate(*e.a, vars) - evaluate(*e.b, vars);
        case Op::mul:
            return evaluate(*e.a, vars) * evaluate(*e.b, vars);
        case Op::div:
            return evaluate(*e.a, vars) / evaluate(*e.b, vars);
        case Op::pow: {
            int n = 0;
            if (integer_exponent(*e.b, &n)) return int_power(evaluate(*e.a, vars), n);
            return std::pow(evaluate(*e.a, vars), evaluate(*e.b, vars));
        }
        case Op::neg:
            return -evaluate(*e.a, vars);
        case Op::call:
            return function_of(e.name)(evaluate(*e.a, vars));
    }
    return 0;
}

UnaryFunction function_of(std::string_view f) {
    static constexpr struct {
        std::string_view name;
        UnaryFunction fn;
    } table[] = {
        {"sin", law_sin},
        {"cos", law_cos},
        {"tan", [](double x) { return std::tan(x); }},
        {"asin", [](double x) { return std::asin(x); }},
        {"acos", [](double x) { return std::acos(x); }},
        {"atan", [](double x) { return std::atan(x); }},
        {"sinh", [](double x) { return std::sinh(x); }},
        {"cosh", [](double x) { return std::cosh(x); }},
        {"tanh", [](double x) { return std::tanh(x); }},
        {"exp", law_exp},
        {"log", [](double x) { return std::log(x); }},
        {"sqrt", [](double x) { return std::sqrt(x); }},
        {"abs", [](double x) { return std::fabs(x); }},
        {"sign", sign_of},
    };
    for (const auto& entry : table)
        if (entry.name == f) return entry.fn;
    return nullptr;
}

bool integer_exponent(const Expr& b, int* n) {
    double x = 0;
    if (b.op == Op::number) {
        x = b.value;
    } else if (b.op == Op::neg && b.a->op == Op::number) {
        x = -b.a->value;
    } else {
        return false;
    }
    if (!(std::fabs(x) <= kMaxIntPower) || x != std::trunc(x)) return false;
    *n = static_cast<int>(x);
    return true;
}

double int_power(double x, int n) {
    unsigned u = static_cast<unsigned>(n < 0 ? -n : n);
    double r = 1, b = x;
    bool one = true;  // r is still 1: the first factor is taken as it is (1 * b = b)
    while (u != 0) {
        if ((u & 1) != 0) r = one ? b : r * b, one = false;
        u >>= 1;
        if (u != 0) b = b * b;
    }
    return n < 0 ? 1 / r : r;
}

bool depends_on(const Expr& e, std::size_t slot) {
    if (e.op == Op::variable) return e.slot == slot;
    return (e.a && depends_on(*e.a, slot)) || (e.b && depends_on(*e.b, slot));
}

namespace {

/// Appends e's fully parenthesised text to out (piecewise: no temporaries, no false -Wrestrict).
void append_text(const Expr& e, std::string& out) {
    auto binary = [&](char op) {
        out.push_back('(');
        append_text(*e.a, out);
        out.push_back(op);
        append_text(*e.b, out);
        out.push_back(')');
    };
    switch (e.op) {
        case Op::number: {
            char buf[40];
            std::snprintf(buf, sizeof buf, "(%.17g)", e.value);
            out.append(buf);
            return;
        }
        case Op::variable:
            out.append(e.name);
            return;
        case Op::add:
            return binary('+');
        case Op::sub:
            return binary('-');
        case Op::mul:
            return binary('*');
        case Op::div:
            return binary('/');
        case Op::pow:
            return binary('^');
        case Op::neg:
            out.append("(-");
            append_text(*e.a, out);
            out.push_back(')');
            return;
        case Op::call:
            out.append(e.name == "log" ? std::string_view("ln") : std::string_view(e.name));
            out.push_back('(');
            append_text(*e.a, out);
            out.push_back(')');
            return;
    }
}

}  // namespace

std::string muparser_text(const Expr& e) {
    std::string out;
    append_text(e, out);
    return out;
}

}  // namespace phasespace::sim
