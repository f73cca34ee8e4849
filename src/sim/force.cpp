#include "sim/force.h"

#include <muParser.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"

// libgomp's (Debian's muParser runs its bulk mode on an OpenMP team)
extern "C" void omp_set_num_threads(int);

namespace phasespace::sim {
namespace {

struct PresetInfo {
    ForcePreset preset;
    std::string_view name;
    std::string_view formula;
    std::vector<ForceParam> params;
};

const std::vector<PresetInfo>& presets() {
    static const std::vector<PresetInfo> list = {
        {ForcePreset::linear, "linear", "-k*q - c*v", {}},
        {ForcePreset::duffing, "duffing", "-k*q - c*v - beta*q^3", {{"beta", 1}}},
        {ForcePreset::pendulum, "pendulum", "-m*g/L*sin(q) - c*v", {{"g", 9.81}, {"L", 1}}},
        {ForcePreset::van_der_pol, "van-der-pol", "mu*(1 - q^2)*v - k*q - c*v", {{"mu", 1}}},
        {ForcePreset::morse,
         "morse",
         "-2*D*a*exp(-a*q)*(1 - exp(-a*q)) - c*v",
         {{"D", 1}, {"a", 1}}},
    };
    return list;
}

/// The longest text muParser is given (its own limit is 20000 characters in 2.3).
constexpr std::size_t kMaxCompiledLength = 15000;

constexpr std::string_view kFixedVariables[] = {"t", "q", "v", "m", "k", "c"};
constexpr std::string_view kReserved[] = {
    "pi", "sin",  "cos", "tan",  "asin", "acos", "atan",  "sinh", "cosh", "tanh", "exp", "log",
    "ln", "sqrt", "abs", "sign", "e",    "log2", "log10", "rint", "sum",  "avg",  "min", "max"};

void check_param_name(const std::string& n) {
    const bool ident = !n.empty() && n.size() <= 32 &&
                       std::isalpha(static_cast<unsigned char>(n[0])) &&
                       std::all_of(n.begin(), n.end(), [](char ch) {
                           return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
                       });
    if (!ident) {
        throw InvalidInput("parameter name '" + n +
                           "' must be a letter followed by letters, digits or '_' (at most 32 "
                           "characters)");
    }
    for (std::string_view f : kFixedVariables)
        if (f == n)
            throw InvalidInput("parameter name '" + n + "' is a model variable (t, q, v, m, k, c)");
    for (std::string_view f : kReserved)
        if (f == n) throw InvalidInput("parameter name '" + n + "' is a reserved name");
}

/// Closed-form preset evaluation: plain loops the compiler vectorises.
class PresetEvaluator final : public ForceEvaluator {
  public:
    PresetEvaluator(ForcePreset preset, bool drive) : preset_(preset), drive_(drive) {}

    void bind(const ForceColumns& columns, std::size_t n) override { c_ = columns, n_ = n; }

    void force(double t, const double* q, const double* v, double* f) override {
        const double* m = c_.m;
        const double* k = c_.k;
        const double* c = c_.c;
        const std::size_t n = n_;
        switch (preset_) {
            case ForcePreset::linear:
                for (std::size_t i = 0; i < n; ++i) f[i] = -k[i] * q[i] - c[i] * v[i];
                break;
            case ForcePreset::duffing: {
                const double* beta = c_.p[0];
                for (std::size_t i = 0; i < n; ++i)
                    f[i] = -k[i] * q[i] - c[i] * v[i] - beta[i] * (q[i] * q[i] * q[i]);
                break;
            }
            case ForcePreset::pendulum: {
                const double *g = c_.p[0], *len = c_.p[1];
                for (std::size_t i = 0; i < n; ++i)
                    f[i] = -m[i] * g[i] / len[i] * std::sin(q[i]) - c[i] * v[i];
                break;
            }
            case ForcePreset::van_der_pol: {
                const double* mu = c_.p[0];
                for (std::size_t i = 0; i < n; ++i)
                    f[i] = mu[i] * (1 - q[i] * q[i]) * v[i] - k[i] * q[i] - c[i] * v[i];
                break;
            }
            case ForcePreset::morse: {
                const double *d = c_.p[0], *a = c_.p[1];
                for (std::size_t i = 0; i < n; ++i) {
                    const double e = std::exp(-a[i] * q[i]);
                    f[i] = -2 * d[i] * a[i] * e * (1 - e) - c[i] * v[i];
                }
                break;
            }
            case ForcePreset::expression:
                break;
        }
        if (drive_) {
            const std::size_t base = c_.p.size() - 2;
            const double *f0 = c_.p[base], *omega = c_.p[base + 1];
            for (std::size_t i = 0; i < n; ++i) f[i] += f0[i] * std::cos(omega[i] * t);
        }
    }

    void jacobian(double, const double* q, const double* v, double* fq, double* fv) override {
        const double* m = c_.m;
        const double* k = c_.k;
        const double* c = c_.c;
        const std::size_t n = n_;
        switch (preset_) {
            case ForcePreset::linear:
                for (std::size_t i = 0; i < n; ++i) fq[i] = -k[i], fv[i] = -c[i];
                break;
            case ForcePreset::duffing: {
                const double* beta = c_.p[0];
                for (std::size_t i = 0; i < n; ++i)
                    fq[i] = -k[i] - 3 * beta[i] * q[i] * q[i], fv[i] = -c[i];
                break;
            }
            case ForcePreset::pendulum: {
                const double *g = c_.p[0], *len = c_.p[1];
                for (std::size_t i = 0; i < n; ++i)
                    fq[i] = -m[i] * g[i] / len[i] * std::cos(q[i]), fv[i] = -c[i];
                break;
            }
            case ForcePreset::van_der_pol: {
                const double* mu = c_.p[0];
                for (std::size_t i = 0; i < n; ++i) {
                    fq[i] = -2 * mu[i] * q[i] * v[i] - k[i];
                    fv[i] = mu[i] * (1 - q[i] * q[i]) - c[i];
                }
                break;
            }
            case ForcePreset::morse: {
                const double *d = c_.p[0], *a = c_.p[1];
                for (std::size_t i = 0; i < n; ++i) {
                    const double e = std::exp(-a[i] * q[i]);
                    fq[i] = 2 * d[i] * a[i] * a[i] * e * (1 - 2 * e);
                    fv[i] = -c[i];
                }
                break;
            }
            case ForcePreset::expression:
                break;
        }
    }

  private:
    ForcePreset preset_;
    bool drive_;
    ForceColumns c_;
    std::size_t n_ = 0;
};

/// muParser in bulk mode: every variable is a column of kForceBlock values.
class ExpressionEvaluator final : public ForceEvaluator {
  public:
    explicit ExpressionEvaluator(const ForceLaw& law)
        : vars_(law.variables().size(), std::vector<double>(kForceBlock)) {
        // one thread per evaluator: the run's workers are the parallelism
        omp_set_num_threads(1);
        const std::string texts[3] = {muparser_text(*law.tree()), muparser_text(*law.tree_dq()),
                                      muparser_text(*law.tree_dv())};
        for (int j = 0; j < 3; ++j) {
            for (std::size_t s = 0; s < vars_.size(); ++s)
                parsers_[j].DefineVar(law.variables()[s], vars_[s].data());
            parsers_[j].SetExpr(texts[j]);
        }
    }

    void bind(const ForceColumns& columns, std::size_t n) override {
        n_ = n;
        copy(kSlotM, columns.m);
        copy(kSlotK, columns.k);
        copy(kSlotC, columns.c);
        for (std::size_t j = 0; j < columns.p.size(); ++j) copy(kSlotParams + j, columns.p[j]);
    }

    void force(double t, const double* q, const double* v, double* f) override {
        load(t, q, v);
        eval(0, f);
    }

    void jacobian(double t, const double* q, const double* v, double* fq, double* fv) override {
        load(t, q, v);
        eval(1, fq);
        eval(2, fv);
    }

  private:
    void copy(std::size_t slot, const double* x) {
        std::memcpy(vars_[slot].data(), x, n_ * sizeof(double));
    }
    void load(double t, const double* q, const double* v) {
        std::fill_n(vars_[kSlotT].data(), n_, t);
        copy(kSlotQ, q);
        copy(kSlotV, v);
    }
    void eval(int j, double* out) {
        if (n_ == 0) return;
        parsers_[j].Eval(out, static_cast<int>(n_));
    }

    std::vector<std::vector<double>> vars_;
    mu::Parser parsers_[3];
    std::size_t n_ = 0;
};

/// Adaptive Simpson on [a, b] of g, with fa, fm, fb at a, (a + b)/2, b.
template <class G>
double simpson(const G& g, double a, double b, double fa, double fm, double fb, double whole,
               double tol, int depth) {
    const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
    const double flm = g(lm), frm = g(rm);
    const double left = (m - a) / 6 * (fa + 4 * flm + fm),
                 right = (b - m) / 6 * (fm + 4 * frm + fb);
    const double delta = left + right - whole;
    if (depth <= 0 || std::fabs(delta) <= 15 * tol) return left + right + delta / 15;
    return simpson(g, a, m, fa, flm, fm, left, tol / 2, depth - 1) +
           simpson(g, m, b, fm, frm, fb, right, tol / 2, depth - 1);
}

}  // namespace

bool is_force_preset(std::string_view name) {
    return std::any_of(presets().begin(), presets().end(),
                       [&](const PresetInfo& p) { return p.name == name; });
}

std::string force_preset_names() {
    std::string out;
    for (const PresetInfo& p : presets()) out += (out.empty() ? "" : ", ") + std::string(p.name);
    return out;
}

std::shared_ptr<const ForceLaw> ForceLaw::make(std::string_view name,
                                               std::vector<std::string> expression_params,
                                               bool drive) {
    auto law = std::make_shared<ForceLaw>();
    const PresetInfo* preset = nullptr;
    for (const PresetInfo& p : presets())
        if (p.name == name) preset = &p;
    if (preset != nullptr) {
        law->preset_ = preset->preset;
        law->formula_ = preset->formula;
        law->params_ = preset->params;
        law->drive_ = drive;
        if (drive) {
            law->formula_ += " + F0*cos(Omega*t)";
            law->params_.push_back({"F0", 0});
            law->params_.push_back({"Omega", 1});
        }
    } else {
        if (drive) {
            throw InvalidInput(
                "a drive adds to a preset force law; write F0*cos(Omega*t) into the expression");
        }
        law->preset_ = ForcePreset::expression;
        law->formula_ = std::string(name);
        for (std::string& p : expression_params) {
            check_param_name(p);
            for (const ForceParam& other : law->params_)
                if (other.name == p) throw InvalidInput("parameter '" + p + "' is given twice");
            law->params_.push_back({std::move(p), 0});
        }
    }
    for (std::string_view v : kFixedVariables) law->variables_.emplace_back(v);
    for (const ForceParam& p : law->params_) law->variables_.push_back(p.name);
    law->tree_ = parse_expression(law->formula_, law->variables_);
    law->dq_ = differentiate(law->tree_, kSlotQ);
    law->dv_ = differentiate(law->tree_, kSlotV);
    if (law->preset_ == ForcePreset::expression) {
        // what muParser is given: refused here, not in a worker thread
        for (const ExprPtr& e : {law->tree_, law->dq_, law->dv_}) {
            const std::string text = muparser_text(*e);
            if (text.size() > kMaxCompiledLength) {
                throw ExpressionError(1, "its derivatives are too long to compile (" +
                                             std::to_string(text.size()) + " characters, at most " +
                                             std::to_string(kMaxCompiledLength) +
                                             "); simplify the expression");
            }
            try {
                mu::Parser p;
                double x = 0;
                for (const std::string& v : law->variables_) p.DefineVar(v, &x);
                p.SetExpr(text);
                (void)p.Eval();
            } catch (const mu::Parser::exception_type& err) {
                throw ExpressionError(1, "muParser refuses it: " + err.GetMsg());
            }
        }
    }
    law->depends_t_ = depends_on(*law->tree_, kSlotT);
    // presets: the damping -c v is the linear model's; only van der Pol depends on v otherwise
    law->depends_v_ = preset != nullptr ? law->preset_ == ForcePreset::van_der_pol
                                        : depends_on(*law->tree_, kSlotV);
    return law;
}

std::string ForceLaw::name() const {
    for (const PresetInfo& p : presets())
        if (p.preset == preset_) return std::string(p.name);
    return "expression";
}

std::unique_ptr<ForceEvaluator> ForceLaw::evaluator() const {
    if (preset_ == ForcePreset::expression) return std::make_unique<ExpressionEvaluator>(*this);
    return std::make_unique<PresetEvaluator>(preset_, drive_);
}

std::optional<double> ForceLaw::potential(double q, std::span<const double> vars) const {
    if (depends_t_ || depends_v_) return std::nullopt;
    const double k = vars[kSlotK];
    switch (preset_) {
        case ForcePreset::linear:
            return 0.5 * k * q * q;
        case ForcePreset::duffing:
            return 0.5 * k * q * q + 0.25 * vars[kSlotParams] * q * q * q * q;
        case ForcePreset::pendulum:
            return vars[kSlotM] * vars[kSlotParams] / vars[kSlotParams + 1] * (1 - std::cos(q));
        case ForcePreset::morse: {
            const double u = 1 - std::exp(-vars[kSlotParams + 1] * q);
            return vars[kSlotParams] * u * u;
        }
        case ForcePreset::van_der_pol:
            return std::nullopt;
        case ForcePreset::expression:
            break;
    }
    std::vector<double> x(vars.begin(), vars.end());
    x[kSlotT] = 0, x[kSlotV] = 0;
    auto f = [&](double s) {
        x[kSlotQ] = s;
        return evaluate(*tree_, x);
    };
    if (q == 0) return 0.0;
    const double fa = f(0), fm = f(0.5 * q), fb = f(q);
    const double whole = q / 6 * (fa + 4 * fm + fb);
    const double tol = 1e-12 * std::max(1.0, std::fabs(whole));
    return -simpson(f, 0.0, q, fa, fm, fb, whole, tol, 40);
}

}  // namespace phasespace::sim
