#include "sim/force.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "core/error.h"
#include "sim/column_program.h"
#include "sim/force_kernels.h"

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

/// The longest fully parenthesised text (muparser_text) of a law or its derivatives.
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

/// Column programs of f, df/dq, df/dv (sim/column_program.h) over the bound columns.
class ProgramEvaluator final : public ForceEvaluator {
  public:
    explicit ProgramEvaluator(const ForceLaw& law)
        : programs_{ColumnProgram(law.tree(), law.variables().size(), kSlotT),
                    ColumnProgram(law.tree_dq(), law.variables().size(), kSlotT),
                    ColumnProgram(law.tree_dv(), law.variables().size(), kSlotT)},
          columns_(law.variables().size(), nullptr),
          uniform_(std::make_unique<bool[]>(law.variables().size())) {
        std::size_t size = 0;
        for (const ColumnProgram& p : programs_) size = std::max(size, p.scratch_size());
        scratch_.resize(size);
    }

    void bind(const ForceColumns& columns, std::size_t n) override {
        n_ = n;
        columns_[kSlotM] = columns.m;
        columns_[kSlotK] = columns.k;
        columns_[kSlotC] = columns.c;
        for (std::size_t j = 0; j < columns.p.size(); ++j) columns_[kSlotParams + j] = columns.p[j];
        for (std::size_t i = 0; i < n; ++i) inv_m_[i] = 1 / columns.m[i];
        // a parameter with one value over the block is read as that value (the same bits)
        for (std::size_t s = kSlotM; s < columns_.size(); ++s) {
            const double* x = columns_[s];
            uniform_[s] =
                n > 0 && std::all_of(x, x + n, [&](double y) {
                    return std::bit_cast<std::uint64_t>(y) == std::bit_cast<std::uint64_t>(x[0]);
                });
        }
    }

    /// f times the springs' 1/m (a product, not a quotient: last bits may differ from f / m),
    /// in the pass of f's last instruction.
    void acceleration(double t, const double* q, const double* v, const double*, std::size_t,
                      double* a) override {
        run(0, t, q, v, a, inv_m_);
    }

    void force(double t, const double* q, const double* v, double* f) override {
        run(0, t, q, v, f);
    }

    void jacobian(double t, const double* q, const double* v, double* fq, double* fv) override {
        run(1, t, q, v, fq);
        run(2, t, q, v, fv);
    }

  private:
    void run(int j, double t, const double* q, const double* v, double* out,
             const double* scale = nullptr) {
        columns_[kSlotQ] = q;
        columns_[kSlotV] = v;
        // 1/m is uniform where m is
        programs_[j].run(columns_, t, n_, scratch_.data(), out, scale, uniform_.get(),
                         uniform_[kSlotM]);
    }

    ColumnProgram programs_[3];
    std::vector<const double*> columns_;
    std::unique_ptr<bool[]> uniform_;  ///< per variable: one value over the bound block
    std::vector<double> scratch_;
    double inv_m_[kForceBlock];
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

void PresetEvaluator::bind(const ForceColumns& columns, std::size_t n) {
    c_ = columns, n_ = n;
    const double* m = c_.m;
    const double* k = c_.k;
    const double* c = c_.c;
    for (std::size_t i = 0; i < n; ++i) nk_[i] = -k[i] / m[i], g_[i] = c[i] / m[i];
    switch (preset_) {
        case ForcePreset::duffing:
        case ForcePreset::van_der_pol:
            for (std::size_t i = 0; i < n; ++i) p0_[i] = c_.p[0][i] / m[i];
            break;
        case ForcePreset::pendulum:
            for (std::size_t i = 0; i < n; ++i) p0_[i] = c_.p[0][i] / c_.p[1][i];
            break;
        case ForcePreset::morse:
            for (std::size_t i = 0; i < n; ++i) {
                p0_[i] = 2 * c_.p[0][i] * c_.p[1][i] / m[i];
                p1_[i] = c_.p[1][i];
            }
            break;
        case ForcePreset::linear:
        case ForcePreset::expression:
            break;
    }
    if (drive_) {
        const std::size_t base = c_.p.size() - 2;
        for (std::size_t i = 0; i < n; ++i) f0_[i] = c_.p[base][i] / m[i];
        std::copy_n(c_.p[base + 1], n, omega_);
        uniform_omega_ = std::all_of(omega_, omega_ + n, [&](double w) {
            return std::bit_cast<std::uint64_t>(w) == std::bit_cast<std::uint64_t>(omega_[0]);
        });
    }
}

void PresetEvaluator::drive_at(double t, double* d) {
    const std::size_t n = n_;
    if (uniform_omega_ && n > 0) {
        // one Omega in the block: one cosine, the bits cos_columns gives every lane
        const double c = law_cos(omega_[0] * t);
        for (std::size_t i = 0; i < n; ++i) d[i] = f0_[i] * c;
        return;
    }
    for (std::size_t i = 0; i < n; ++i) scratch_[i] = omega_[i] * t;
    cos_columns(scratch_, d, n);
    for (std::size_t i = 0; i < n; ++i) d[i] = f0_[i] * d[i];
}

void PresetEvaluator::acceleration(double t, const double* q, const double* v, const double*,
                                   std::size_t n, double* a) {
    switch (preset_) {
        case ForcePreset::linear:
            for (std::size_t i = 0; i < n; ++i) a[i] = lane<ForcePreset::linear>(i, q[i], v[i]);
            break;
        case ForcePreset::duffing:
            for (std::size_t i = 0; i < n; ++i) a[i] = lane<ForcePreset::duffing>(i, q[i], v[i]);
            break;
        case ForcePreset::van_der_pol:
            for (std::size_t i = 0; i < n; ++i)
                a[i] = lane<ForcePreset::van_der_pol>(i, q[i], v[i]);
            break;
        case ForcePreset::pendulum:
            sin_columns(q, scratch_, n);
            for (std::size_t i = 0; i < n; ++i) a[i] = -p0_[i] * scratch_[i] - g_[i] * v[i];
            break;
        case ForcePreset::morse:
            for (std::size_t i = 0; i < n; ++i) scratch_[i] = -p1_[i] * q[i];
            exp_columns(scratch_, scratch_, n);
            for (std::size_t i = 0; i < n; ++i) {
                const double e = scratch_[i];
                a[i] = -p0_[i] * e * (1 - e) - g_[i] * v[i];
            }
            break;
        case ForcePreset::expression:
            break;
    }
    if (drive_) {
        double d[kForceBlock];
        drive_at(t, d);
        for (std::size_t i = 0; i < n; ++i) a[i] = a[i] + d[i];
    }
}

void PresetEvaluator::force(double t, const double* q, const double* v, double* f) {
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
            sin_columns(q, scratch_, n);
            for (std::size_t i = 0; i < n; ++i)
                f[i] = -m[i] * g[i] / len[i] * scratch_[i] - c[i] * v[i];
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
            for (std::size_t i = 0; i < n; ++i) scratch_[i] = -a[i] * q[i];
            exp_columns(scratch_, scratch_, n);
            for (std::size_t i = 0; i < n; ++i) {
                const double e = scratch_[i];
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
        for (std::size_t i = 0; i < n; ++i) scratch_[i] = omega[i] * t;
        cos_columns(scratch_, scratch_, n);
        for (std::size_t i = 0; i < n; ++i) f[i] += f0[i] * scratch_[i];
    }
}

void PresetEvaluator::jacobian(double, const double* q, const double* v, double* fq, double* fv) {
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
            cos_columns(q, scratch_, n);
            for (std::size_t i = 0; i < n; ++i)
                fq[i] = -m[i] * g[i] / len[i] * scratch_[i], fv[i] = -c[i];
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
            for (std::size_t i = 0; i < n; ++i) scratch_[i] = -a[i] * q[i];
            exp_columns(scratch_, scratch_, n);
            for (std::size_t i = 0; i < n; ++i) {
                const double e = scratch_[i];
                fq[i] = 2 * d[i] * a[i] * a[i] * e * (1 - 2 * e);
                fv[i] = -c[i];
            }
            break;
        }
        case ForcePreset::expression:
            break;
    }
}

bool is_force_preset(std::string_view name) {
    return std::any_of(presets().begin(), presets().end(),
                       [&](const PresetInfo& p) { return p.name == name; });
}

std::vector<std::string_view> force_presets() {
    std::vector<std::string_view> names;
    for (const PresetInfo& p : presets()) names.push_back(p.name);
    return names;
}

std::string force_preset_names() {
    std::string out;
    for (const std::string_view name : force_presets()) {
        if (!out.empty()) out += ", ";
        out += name;
    }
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
        // the derivatives' size bounds the column programs (and their recursive compilation)
        for (const ExprPtr& e : {law->tree_, law->dq_, law->dv_}) {
            const std::string text = muparser_text(*e);
            if (text.size() > kMaxCompiledLength) {
                throw ExpressionError(1, "its derivatives are too long to compile (" +
                                             std::to_string(text.size()) + " characters, at most " +
                                             std::to_string(kMaxCompiledLength) +
                                             "); simplify the expression");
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
    if (preset_ == ForcePreset::expression) return std::make_unique<ProgramEvaluator>(*this);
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
