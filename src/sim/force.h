#pragma once
// Force laws m q'' = f(t, q, v): the linear spring (the default, stepped by each scheme's own
// kernel), the presets duffing, pendulum, van-der-pol and morse, and user expressions of t, q,
// v, m, k, c and named parameters (sim/expression.h, compiled into column programs,
// sim/column_program.h). Any law but an expression may add a drive F0 cos(Omega t). Parameters are
// columns of the ensemble (Ensemble::p), one value per spring, so that they vary across it like k,
// m, c.

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/expression.h"

namespace phasespace::sim {

enum class ForcePreset { linear, duffing, pendulum, van_der_pol, morse, expression };

/// A named parameter of a force law and its default (presets; an expression's have none).
struct ForceParam {
    std::string name;
    double default_value = 0;
};

/// The parameters of a block of n springs: pointers to n values each.
struct ForceColumns {
    const double* m = nullptr;
    const double* k = nullptr;
    const double* c = nullptr;
    std::vector<const double*> p;  ///< one per ForceLaw::params(), in that order
};

/// Evaluates a force law over a block of springs; one per thread (it keeps scratch columns).
class ForceEvaluator {
  public:
    virtual ~ForceEvaluator() = default;
    /// Sets the parameters of the next calls' n springs (n <= kForceBlock).
    virtual void bind(const ForceColumns& columns, std::size_t n) = 0;
    /// @param[out] f  n forces [N] at time t [s] and states q, v
    virtual void force(double t, const double* q, const double* v, double* f) = 0;
    /// @param[out] fq, fv  n partial derivatives df/dq [N/m], df/dv [N s/m]
    virtual void jacobian(double t, const double* q, const double* v, double* fq, double* fv) = 0;
    /// @param[out] a  n accelerations f / m [m/s^2] at t, q, v; m the bound springs' masses.
    /// The default divides force(); presets use per-spring coefficients computed by bind()
    /// (-k/m, ...), whose last bits may differ from f / m.
    virtual void acceleration(double t, const double* q, const double* v, const double* m,
                              std::size_t n, double* a) {
        force(t, q, v, a);
        for (std::size_t i = 0; i < n; ++i) a[i] = a[i] / m[i];
    }
};

/// Springs one evaluator call takes at most.
inline constexpr std::size_t kForceBlock = 256;

/// A force law: what it is, its parameters, and how to evaluate it.
class ForceLaw {
  public:
    /// The law called `name` ("linear", "duffing", "pendulum", "van-der-pol", "morse") or, for
    /// any other text, an expression over t, q, v, m, k, c and `expression_params`. `drive`
    /// adds F0 cos(Omega t) (parameters F0 and Omega) to a preset. Throws ExpressionError /
    /// InvalidInput.
    static std::shared_ptr<const ForceLaw> make(std::string_view name,
                                                std::vector<std::string> expression_params = {},
                                                bool drive = false);

    ForcePreset preset() const { return preset_; }
    /// "duffing", ..., or "expression".
    std::string name() const;
    /// The law as an expression text (a preset's formula), e.g. "-k*q - c*v - beta*q^3".
    const std::string& formula() const { return formula_; }
    /// The per-spring parameters beyond m, k, c, in column order.
    const std::vector<ForceParam>& params() const { return params_; }
    bool drive() const { return drive_; }
    /// The linear model without drive: stepped by the schemes' own kernels.
    bool is_linear() const { return preset_ == ForcePreset::linear && !drive_; }
    bool depends_on_v() const { return depends_v_; }
    bool depends_on_t() const { return depends_t_; }

    /// A fresh evaluator (presets: closed-form C++ loops; expressions: column programs).
    std::unique_ptr<ForceEvaluator> evaluator() const;

    /// The variables of the expression tree: t, q, v, m, k, c, then params() (their slots).
    const std::vector<std::string>& variables() const { return variables_; }
    /// The force and its derivatives as trees (for presets: the formula's).
    const ExprPtr& tree() const { return tree_; }
    const ExprPtr& tree_dq() const { return dq_; }
    const ExprPtr& tree_dv() const { return dv_; }

    /// The potential V(q) = -integral_0^q f(0, s, 0) ds for a law of q alone, at one spring:
    /// closed form for presets, adaptive Simpson quadrature for expressions; nullopt when f
    /// depends on v or t (no conserved energy). `vars` as for evaluate() (t, q, v ignored).
    std::optional<double> potential(double q, std::span<const double> vars) const;
    /// Whether the law has a conserved energy m v^2 / 2 + V(q).
    bool conservative() const { return !depends_v_ && !depends_t_; }

  private:
    ForcePreset preset_ = ForcePreset::linear;
    std::string formula_;
    std::vector<ForceParam> params_;
    std::vector<std::string> variables_;
    bool drive_ = false, depends_v_ = false, depends_t_ = false;
    ExprPtr tree_, dq_, dv_;
};

using ForcePtr = std::shared_ptr<const ForceLaw>;

/// Slots of the fixed variables in ForceLaw::variables().
inline constexpr std::size_t kSlotT = 0, kSlotQ = 1, kSlotV = 2, kSlotM = 3, kSlotK = 4, kSlotC = 5,
                             kSlotParams = 6;

/// Whether `name` is a preset's ("linear", "duffing", ...), not an expression.
bool is_force_preset(std::string_view name);

/// The known preset names, for messages.
std::string force_preset_names();

/// The presets' names in their order, "linear" first.
std::vector<std::string_view> force_presets();

}  // namespace phasespace::sim
