#include "sim/force_step.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <type_traits>

#include "sim/force_kernels.h"

namespace phasespace::sim {
namespace {

constexpr std::size_t B = kForceBlock;
/// Packs of eight springs a fused tile keeps across its steps (lanes()): 8, as the linear
/// kernels' tiles (measured: symplectic Euler on duffing 1.7x faster than with 4, on the
/// pendulum 1.8x faster than with 2; RK4 the same with 2 to 16).
constexpr std::size_t kLanePacks = 8;

/// Yoshida's triple-jump weights w1, w0 = -2^(1/3) w1, w1 (sim/schemes/yoshida4.cpp's, in
/// double): the fractions of dt of its three Verlet steps.
struct YoshidaWeights {
    double w1, w0;
};
/// The weights as every Yoshida step below takes them (one definition, the same bits).
YoshidaWeights yoshida_weights() {
    const double cbrt2 = std::cbrt(2.0);
    const double w1 = 1 / (2 - cbrt2);
    return {w1, -cbrt2 * w1};
}

/// Scratch columns of one block.
struct Scratch {
    explicit Scratch(int stages)
        : kq(static_cast<std::size_t>(std::max(stages, 1)) * B),
          kv(static_cast<std::size_t>(std::max(stages, 1)) * B) {}
    std::vector<double> kq, kv;
    double qs[B], vs[B], f[B], fq[B], fv[B], w[B], r[B];
    bool done[B];
};

class Stepper {
  public:
    Stepper(const ForceMethod& method, ForceEvaluator& eval, const double* m, std::size_t n,
            const ForceStepParams& p, std::vector<double>* trace)
        : method_(method), eval_(eval), m_(m), n_(n), p_(p), s_(method.stages), trace_(trace) {
        const int s = method.stages;
        for (int i = 0; i < s; ++i) {
            double ci = 0;
            for (int j = 0; j < i; ++j) ci += method.a[static_cast<std::size_t>(i * s + j)];
            c_.push_back(ci);
        }
        // dt a_ij and dt b_i as the stages multiply them in: (dt * a) * k
        for (int i = 0; i < s; ++i) {
            for (int j = 0; j < s; ++j)
                da_.push_back(p.dt * method.a[static_cast<std::size_t>(i * s + j)]);
            db_.push_back(p.dt * method.b[static_cast<std::size_t>(i)]);
        }
        if (method.kind == ForceMethod::Kind::runge_kutta) rk_shape_ = rk_shape(method);
        auto* preset = dynamic_cast<PresetEvaluator*>(&eval);
        if (preset != nullptr && (preset->lanewise() || preset->kernel_lanes())) preset_ = preset;
    }

    /// One step from time t (global step index `step` before it). Returns a failure.
    std::optional<NewtonFailureAt> step(double t, std::int64_t step, double* q, double* v) {
        if (preset_ != nullptr && fused(t, q, v)) return std::nullopt;
        const double dt = p_.dt;
        switch (method_.kind) {
            case ForceMethod::Kind::runge_kutta:
                if (!(rk_shape_ != RkShape::column && column_rk_of(t, q, v))) runge_kutta(t, q, v);
                break;
            case ForceMethod::Kind::symplectic_euler:
                accel(t, q, v, s_.f);
                for (std::size_t i = 0; i < n_; ++i)
                    v[i] = v[i] + dt * s_.f[i], q[i] = q[i] + dt * v[i];
                break;
            case ForceMethod::Kind::symplectic_euler_q:
                for (std::size_t i = 0; i < n_; ++i) q[i] = q[i] + dt * v[i];
                accel(t + dt, q, v, s_.f);
                for (std::size_t i = 0; i < n_; ++i) v[i] = v[i] + dt * s_.f[i];
                break;
            case ForceMethod::Kind::velocity_verlet:
                return verlet(t, dt, step, q, v);
            case ForceMethod::Kind::yoshida4: {
                const auto [w1, w0] = yoshida_weights();
                if (auto failed = verlet(t, w1 * dt, step, q, v)) return failed;
                if (auto failed = verlet(t + w1 * dt, w0 * dt, step, q, v)) return failed;
                return verlet(t + (w1 + w0) * dt, w1 * dt, step, q, v);
            }
            case ForceMethod::Kind::backward_euler:
                return newton(t, step, q, v, false);
            case ForceMethod::Kind::implicit_midpoint:
                return newton(t, step, q, v, true);
        }
        return std::nullopt;
    }

  private:
    /// Which fused form an explicit tableau takes (column: none).
    enum class RkShape { column, diagonal, dense };
    static RkShape rk_shape(const ForceMethod& m) {
        const int s = m.stages;
        bool diagonal = true, dense = true;
        for (int i = 0; i < s; ++i) {
            if (m.b[static_cast<std::size_t>(i)] == 0) return RkShape::column;
            for (int j = 0; j < i; ++j) {
                const bool zero = m.a[static_cast<std::size_t>(i * s + j)] == 0;
                dense &= !zero;
                diagonal &= j == i - 1 ? !zero : zero;
            }
        }
        return diagonal ? RkShape::diagonal : dense ? RkShape::dense : RkShape::column;
    }

    /// a = f / m at (t, q, v) into `a`.
    /// Newton's residuals r = w - v - h f / m of the lanes not done (f at the current w), each
    /// lane done once |r| <= tol max(1, |w|, |v|, |h f/m|): relative to the terms r is made of,
    /// whose rounding is its floor. Whether every lane is done.
    bool residuals(const double* v, double h) {
        bool all = true;
        for (std::size_t i = 0; i < n_; ++i) {
            if (s_.done[i]) continue;
            const double kick = h * s_.f[i] / m_[i];
            s_.r[i] = s_.w[i] - v[i] - kick;
            const double scale =
                std::max({1.0, std::fabs(s_.w[i]), std::fabs(v[i]), std::fabs(kick)});
            if (std::fabs(s_.r[i]) <= p_.newton_tolerance * scale) {
                s_.done[i] = true;
            } else {
                all = false;
            }
        }
        return all;
    }

    void accel(double t, const double* q, const double* v, double* a) {
        eval_.acceleration(t, q, v, m_, n_, a);
    }

    /// A whole step of a preset whose acceleration is inline arithmetic (force_kernels.h),
    /// fused into one loop over the block; the same operations per spring as the column path
    /// below. Whether the scheme had such a step.
    bool fused(double t, double* q, double* v) {
        switch (preset_->preset()) {
            case ForcePreset::linear:
                return fused_as<ForcePreset::linear>(t, q, v);
            case ForcePreset::duffing:
                return fused_as<ForcePreset::duffing>(t, q, v);
            case ForcePreset::van_der_pol:
                return fused_as<ForcePreset::van_der_pol>(t, q, v);
            default:
                return false;
        }
    }
    template <ForcePreset P>
    bool fused_as(double t, double* q, double* v) {
        return preset_->drive() ? fused_with<P, true>(t, q, v) : fused_steps_as<P, false>(1, q, v);
    }

  public:
    /// `steps` steps at once from global step `first`, each spring's state in registers across
    /// them, when the law is a preset (without drive, or with one Omega in the block: its
    /// cosines at the chunk's stage times are one table, each spring's drive F0/m times them, as
    /// drive_at() gives) and the scheme fuses; the same bits as one step at a time. Whether it
    /// did (steps = 0: whether it would).
    bool fused_steps(std::int64_t first, std::int64_t steps, double* q, double* v) {
        if (preset_ == nullptr) return false;
        if (preset_->drive()) {
            if (!preset_->uniform_drive()) return false;
            if (!drive_table(first, steps)) return false;
            return fused_steps_of<true>(steps, q, v);
        }
        return fused_steps_of<false>(steps, q, v);
    }
    /// Whether step() is explicit (no Newton solve, never fails): every Runge-Kutta tableau the
    /// stepper takes, the symplectic Euler pair, and Verlet and Yoshida for f of q alone.
    bool explicit_steps() const {
        switch (method_.kind) {
            case ForceMethod::Kind::runge_kutta:
            case ForceMethod::Kind::symplectic_euler:
            case ForceMethod::Kind::symplectic_euler_q:
                return true;
            case ForceMethod::Kind::velocity_verlet:
            case ForceMethod::Kind::yoshida4:
                return !p_.v_dependent;
            case ForceMethod::Kind::backward_euler:
            case ForceMethod::Kind::implicit_midpoint:
                return false;
        }
        return false;
    }
    /// Whether the last fused_steps() met an argument past a kernel's range (its result is
    /// then to be retaken by single steps).
    bool out_of_range() const { return out_of_range_; }

  private:
    template <bool Drive>
    bool fused_steps_of(std::int64_t steps, double* q, double* v) {
        switch (preset_->preset()) {
            case ForcePreset::linear:
                return fused_steps_as<ForcePreset::linear, Drive>(steps, q, v);
            case ForcePreset::duffing:
                return fused_steps_as<ForcePreset::duffing, Drive>(steps, q, v);
            case ForcePreset::van_der_pol:
                return fused_steps_as<ForcePreset::van_der_pol, Drive>(steps, q, v);
            case ForcePreset::pendulum:
                return fused_steps_as<ForcePreset::pendulum, Drive>(steps, q, v);
            case ForcePreset::morse:
                return fused_steps_as<ForcePreset::morse, Drive>(steps, q, v);
            default:
                return false;
        }
    }

    /// The drive's cosines cos(Omega t) at the stage times of steps [first, first + steps), the
    /// times one step at a time takes (t = step dt, then as each scheme's step forms them), into
    /// drive_tab_ (evals_per_step_ a step). False for a scheme without a fused step.
    bool drive_table(std::int64_t first, std::int64_t steps) {
        const double dt = p_.dt;
        std::vector<double> at;  // one step's stage times, offsets from t formed as below
        auto times = [&](double t) {
            at.clear();
            switch (method_.kind) {
                case ForceMethod::Kind::runge_kutta:
                    for (int i = 0; i < method_.stages; ++i)
                        at.push_back(t + c_[static_cast<std::size_t>(i)] * dt);
                    break;
                case ForceMethod::Kind::symplectic_euler:
                    at.push_back(t);
                    break;
                case ForceMethod::Kind::symplectic_euler_q:
                    at.push_back(t + dt);
                    break;
                case ForceMethod::Kind::velocity_verlet:
                    at.push_back(t), at.push_back(t + dt);
                    break;
                case ForceMethod::Kind::yoshida4: {
                    const auto [w1, w0] = yoshida_weights();
                    const double t1 = t + w1 * dt, t2 = t + (w1 + w0) * dt;
                    at.push_back(t), at.push_back(t + w1 * dt);
                    at.push_back(t1), at.push_back(t1 + w0 * dt);
                    at.push_back(t2), at.push_back(t2 + w1 * dt);
                    break;
                }
                case ForceMethod::Kind::backward_euler:
                case ForceMethod::Kind::implicit_midpoint:
                    break;
            }
        };
        times(0);
        if (at.empty()) return false;
        evals_per_step_ = at.size();
        drive_tab_.resize(evals_per_step_ * static_cast<std::size_t>(steps));
        const double omega = preset_->drive_omega();
        for (std::int64_t k = 0; k < steps; ++k) {
            times(static_cast<double>(first + k) * dt);
            for (std::size_t i = 0; i < at.size(); ++i)
                drive_tab_[static_cast<std::size_t>(k) * evals_per_step_ + i] = omega * at[i];
        }
        // the cosines as one column (vectorised; the bits of law_cos, as drive_at() takes them)
        cos_columns(drive_tab_.data(), drive_tab_.data(), drive_tab_.size());
        return true;
    }

    /// Runs `step(l, k, q, v, o)` for k = 0 .. steps - 1 on every spring l: for the presets of
    /// inline arithmetic on packs of eight springs (sim/pack.h), a tile of kLanePacks packs in
    /// registers across the steps as in the linear kernels; otherwise 64 springs at a time
    /// through arrays the compiler vectorises (the range-checked sin and exp); the rest one by
    /// one. A pack's lanes take the scalar operations, so every spring gets the same bits.
    template <ForcePreset P, class StepLane>
    void lanes(std::int64_t steps, double* q, double* v, const StepLane& step) {
        constexpr std::size_t W = 64;
        std::size_t l = 0;
        double outside = 0;
        {
            constexpr std::size_t K = kLanePacks, L = kPackLanes;
            Pack oo = {};
            for (; l + K * L <= n_; l += K * L) {
                Pack qq[K], vv[K];
                std::memcpy(qq, q + l, sizeof qq);
                std::memcpy(vv, v + l, sizeof vv);
                for (std::int64_t k = 0; k < steps; ++k) {
#pragma GCC unroll 8
                    for (std::size_t j = 0; j < K; ++j) step(l + j * L, k, qq[j], vv[j], oo);
                }
                std::memcpy(q + l, qq, sizeof qq);
                std::memcpy(v + l, vv, sizeof vv);
            }
            for (std::size_t j = 0; j < L; ++j) outside = outside + oo[j];
        }
        for (; l + W <= n_; l += W) {
            double qq[W], vv[W], oo[W] = {};
            for (std::size_t j = 0; j < W; ++j) qq[j] = q[l + j], vv[j] = v[l + j];
            for (std::int64_t k = 0; k < steps; ++k)
                for (std::size_t j = 0; j < W; ++j) step(l + j, k, qq[j], vv[j], oo[j]);
            for (std::size_t j = 0; j < W; ++j) q[l + j] = qq[j], v[l + j] = vv[j];
            for (std::size_t j = 0; j < W; ++j) outside = outside + oo[j];
        }
        for (; l < n_; ++l) {
            double qq = q[l], vv = v[l], oo = 0;
            for (std::int64_t k = 0; k < steps; ++k) step(l, k, qq, vv, oo);
            q[l] = qq, v[l] = vv;
            outside = outside + oo;
        }
        out_of_range_ = outside != 0;
    }

    /// Spring l's acceleration of preset P (drive aside), range-checked for sin and exp; T a
    /// double, or a Pack of springs l .. l + 7 for the presets of inline arithmetic.
    template <ForcePreset P, class T, class O>
    static T acc(const PresetEvaluator& e, std::size_t l, T q, T v, O& o) {
        if constexpr (P == ForcePreset::pendulum || P == ForcePreset::morse) {
            return e.lane_checked<P>(l, q, v, o);
        } else {
            return e.lane<P>(l, q, v);
        }
    }

    /// acc() plus, with a drive, spring l's F0/m times the cosine of evaluation `at` of step k
    /// (drive_tab_): the acceleration drive_at() adds.
    template <ForcePreset P, bool Drive, class T, class O>
    T acc_at(const PresetEvaluator& e, std::size_t l, std::int64_t k, std::size_t at, T q, T v,
             O& o) const {
        T a = acc<P>(e, l, q, v, o);
        if constexpr (Drive)
            a = a + e.template drive_amplitude<T>(l) *
                        drive_tab_[static_cast<std::size_t>(k) * evals_per_step_ + at];
        return a;
    }

    template <ForcePreset P, bool Drive>
    bool fused_steps_as(std::int64_t steps, double* q, double* v) {
        const PresetEvaluator& e = *preset_;
        const double dt = p_.dt;
        switch (method_.kind) {
            case ForceMethod::Kind::runge_kutta:
                switch (rk_shape_) {
                    case RkShape::column:
                        return false;
                    case RkShape::diagonal:
                        return rk_steps_of<P, Drive, true>(steps, q, v);
                    case RkShape::dense:
                        return rk_steps_of<P, Drive, false>(steps, q, v);
                }
                return false;
            case ForceMethod::Kind::symplectic_euler:
                lanes<P>(steps, q, v,
                         [&](std::size_t l, std::int64_t k, auto& x, auto& u, auto& o) {
                             u = u + dt * acc_at<P, Drive>(e, l, k, 0, x, u, o);
                             x = x + dt * u;
                         });
                return true;
            case ForceMethod::Kind::symplectic_euler_q:
                lanes<P>(steps, q, v,
                         [&](std::size_t l, std::int64_t k, auto& x, auto& u, auto& o) {
                             x = x + dt * u;
                             u = u + dt * acc_at<P, Drive>(e, l, k, 0, x, u, o);
                         });
                return true;
            case ForceMethod::Kind::velocity_verlet: {
                if (p_.v_dependent) return false;
                const double h2 = dt, h = 0.5 * h2;
                lanes<P>(steps, q, v,
                         [&](std::size_t l, std::int64_t k, auto& x, auto& u, auto& o) {
                             const auto vh = u + h * acc_at<P, Drive>(e, l, k, 0, x, u, o);
                             x = x + h2 * vh;
                             u = vh + h * acc_at<P, Drive>(e, l, k, 1, x, vh, o);
                         });
                return true;
            }
            case ForceMethod::Kind::yoshida4: {
                if (p_.v_dependent) return false;
                const auto [w1, w0] = yoshida_weights();
                const double h2s[3] = {w1 * dt, w0 * dt, w1 * dt};
                lanes<P>(steps, q, v,
                         [&](std::size_t l, std::int64_t k, auto& x, auto& u, auto& o) {
                             for (std::size_t j = 0; j < 3; ++j) {
                                 const double h2 = h2s[j], h = 0.5 * h2;
                                 const auto vh = u + h * acc_at<P, Drive>(e, l, k, 2 * j, x, u, o);
                                 x = x + h2 * vh;
                                 u = vh + h * acc_at<P, Drive>(e, l, k, 2 * j + 1, x, vh, o);
                             }
                         });
                return true;
            }
            case ForceMethod::Kind::backward_euler:
            case ForceMethod::Kind::implicit_midpoint:
                return false;
        }
        return false;
    }

    template <ForcePreset P, bool Drive, bool Diagonal>
    bool rk_steps_of(std::int64_t steps, double* q, double* v) {
        switch (method_.stages) {
            case 1:
                rk_steps<P, Drive, 1, Diagonal>(steps, q, v);
                return true;
            case 2:
                rk_steps<P, Drive, 2, Diagonal>(steps, q, v);
                return true;
            case 3:
                rk_steps<P, Drive, 3, Diagonal>(steps, q, v);
                return true;
            case 4:
                rk_steps<P, Drive, 4, Diagonal>(steps, q, v);
                return true;
            default:
                return false;
        }
    }

    /// fused_rk's step without drive, `steps` times.
    template <ForcePreset P, bool Drive, int S, bool Diagonal>
    void rk_steps(std::int64_t steps, double* q, double* v) {
        const PresetEvaluator& e = *preset_;
        double da[S][S], db[S];
        for (int i = 0; i < S; ++i) {
            for (int j = 0; j < S; ++j) da[i][j] = da_[static_cast<std::size_t>(i * S + j)];
            db[i] = db_[static_cast<std::size_t>(i)];
        }
        lanes<P>(steps, q, v, [&](std::size_t l, std::int64_t k, auto& x, auto& u, auto& o) {
            using T = std::remove_reference_t<decltype(x)>;
            const T q0 = x, v0 = u;
            T kq[S], kv[S];
#pragma GCC unroll 4
            for (int i = 0; i < S; ++i) {
                T qs = q0, vs = v0;
                if constexpr (Diagonal) {
                    if (i > 0)
                        qs = qs + da[i][i - 1] * kq[i - 1], vs = vs + da[i][i - 1] * kv[i - 1];
                } else {
#pragma GCC unroll 4
                    for (int j = 0; j < i; ++j)
                        qs = qs + da[i][j] * kq[j], vs = vs + da[i][j] * kv[j];
                }
                kq[i] = vs,
                kv[i] = acc_at<P, Drive>(e, l, k, static_cast<std::size_t>(i), qs, vs, o);
            }
            T qn = q0, vn = v0;
#pragma GCC unroll 4
            for (int i = 0; i < S; ++i) qn = qn + db[i] * kq[i], vn = vn + db[i] * kv[i];
            x = qn, u = vn;
        });
    }
    template <ForcePreset P, bool Drive>
    bool fused_with(double t, double* q, double* v) {
        const double dt = p_.dt;
        switch (method_.kind) {
            case ForceMethod::Kind::runge_kutta:
                switch (rk_shape_) {
                    case RkShape::column:
                        return false;
                    case RkShape::diagonal:
                        return fused_rk_of<P, Drive, true>(t, q, v);
                    case RkShape::dense:
                        return fused_rk_of<P, Drive, false>(t, q, v);
                }
                return false;
            case ForceMethod::Kind::symplectic_euler: {
                const PresetEvaluator& e = *preset_;
                const double* d = drive_column<Drive>(0, t);
                for (std::size_t l = 0; l < n_; ++l) {
                    double a = e.lane<P>(l, q[l], v[l]);
                    if constexpr (Drive) a = a + d[l];
                    const double vn = v[l] + dt * a;
                    v[l] = vn, q[l] = q[l] + dt * vn;
                }
                return true;
            }
            case ForceMethod::Kind::symplectic_euler_q: {
                const PresetEvaluator& e = *preset_;
                const double* d = drive_column<Drive>(0, t + dt);
                for (std::size_t l = 0; l < n_; ++l) {
                    const double qn = q[l] + dt * v[l];
                    double a = e.lane<P>(l, qn, v[l]);
                    if constexpr (Drive) a = a + d[l];
                    q[l] = qn, v[l] = v[l] + dt * a;
                }
                return true;
            }
            case ForceMethod::Kind::velocity_verlet:
                if (p_.v_dependent) return false;
                fused_verlet<P, Drive>(t, dt, q, v);
                return true;
            case ForceMethod::Kind::yoshida4: {
                if (p_.v_dependent) return false;
                const auto [w1, w0] = yoshida_weights();
                fused_verlet<P, Drive>(t, w1 * dt, q, v);
                fused_verlet<P, Drive>(t + w1 * dt, w0 * dt, q, v);
                fused_verlet<P, Drive>(t + (w1 + w0) * dt, w1 * dt, q, v);
                return true;
            }
            case ForceMethod::Kind::backward_euler:
            case ForceMethod::Kind::implicit_midpoint:
                return false;
        }
        return false;
    }

    /// The drive's accelerations at time t in scratch column `slot` (nullptr without drive).
    template <bool Drive>
    const double* drive_column(int slot, double t) {
        if constexpr (!Drive) {
            return nullptr;
        } else {
            double* d = &drive_[static_cast<std::size_t>(slot) * B];
            preset_->drive_at(t, d);
            return d;
        }
    }

    template <ForcePreset P, bool Drive, bool Diagonal>
    bool fused_rk_of(double t, double* q, double* v) {
        switch (method_.stages) {
            case 1:
                fused_rk<P, Drive, 1, Diagonal>(t, q, v);
                return true;
            case 2:
                fused_rk<P, Drive, 2, Diagonal>(t, q, v);
                return true;
            case 3:
                fused_rk<P, Drive, 3, Diagonal>(t, q, v);
                return true;
            case 4:
                fused_rk<P, Drive, 4, Diagonal>(t, q, v);
                return true;
            default:
                return false;
        }
    }

    /// An explicit Runge-Kutta step of S stages, each spring's stages in registers. Diagonal:
    /// stage i reads stage i - 1 alone (a_ij = 0 for j < i - 1, as in RK4); otherwise every
    /// a_ij is non-zero. Every b_i is non-zero (rk_shape_), so that the terms are the column
    /// path's, which skips zero coefficients.
    template <ForcePreset P, bool Drive, int S, bool Diagonal>
    void fused_rk(double t, double* q, double* v) {
        const PresetEvaluator& e = *preset_;
        for (int i = 0; i < S; ++i)
            drive_column<Drive>(i, t + c_[static_cast<std::size_t>(i)] * p_.dt);
        const double* d = drive_;  // stage i's drive at d[i * B + l]: one array the vectoriser
                                   // sees apart from q and v
        double da[S][S], db[S];
        for (int i = 0; i < S; ++i) {
            for (int j = 0; j < S; ++j) da[i][j] = da_[static_cast<std::size_t>(i * S + j)];
            db[i] = db_[static_cast<std::size_t>(i)];
        }
        for (std::size_t l = 0; l < n_; ++l) {
            const double q0 = q[l], v0 = v[l];
            double kq[S], kv[S];
            // unrolled before the vectoriser sees the lane loop (it takes no nested loops)
#pragma GCC unroll 4
            for (int i = 0; i < S; ++i) {
                double qs = q0, vs = v0;
                if constexpr (Diagonal) {
                    if (i > 0)
                        qs = qs + da[i][i - 1] * kq[i - 1], vs = vs + da[i][i - 1] * kv[i - 1];
                } else {
#pragma GCC unroll 4
                    for (int j = 0; j < i; ++j)
                        qs = qs + da[i][j] * kq[j], vs = vs + da[i][j] * kv[j];
                }
                double a = e.lane<P>(l, qs, vs);
                if constexpr (Drive) a = a + d[static_cast<std::size_t>(i) * B + l];
                kq[i] = vs, kv[i] = a;
            }
            double qn = q0, vn = v0;
#pragma GCC unroll 4
            for (int i = 0; i < S; ++i) qn = qn + db[i] * kq[i], vn = vn + db[i] * kv[i];
            q[l] = qn, v[l] = vn;
        }
    }

    /// A Verlet step of size h2 for an acceleration of q alone (the explicit kicks).
    template <ForcePreset P, bool Drive>
    void fused_verlet(double t, double h2, double* q, double* v) {
        const PresetEvaluator& e = *preset_;
        const double h = 0.5 * h2;
        const double* d0 = drive_column<Drive>(0, t);
        const double* d1 = drive_column<Drive>(1, t + h2);
        for (std::size_t l = 0; l < n_; ++l) {
            double a = e.lane<P>(l, q[l], v[l]);
            if constexpr (Drive) a = a + d0[l];
            const double vh = v[l] + h * a;
            const double qn = q[l] + h2 * vh;
            double a2 = e.lane<P>(l, qn, vh);
            if constexpr (Drive) a2 = a2 + d1[l];
            q[l] = qn, v[l] = vh + h * a2;
        }
    }

    /// A Verlet step of size h2: half kick explicit at (t, q, v), drift, and the second half
    /// kick v' = v_h + h a(t + h2, q', v') implicit in v' (its adjoint, so that the step is
    /// symmetric and of order 2 when f depends on v; for f of q alone it is the explicit kick).
    std::optional<NewtonFailureAt> verlet(double t, double h2, std::int64_t step, double* q,
                                          double* v) {
        const double h = 0.5 * h2;
        accel(t, q, v, s_.f);
        for (std::size_t i = 0; i < n_; ++i) v[i] = v[i] + h * s_.f[i], q[i] = q[i] + h2 * v[i];
        accel(t + h2, q, v, s_.f);
        if (!p_.v_dependent) {
            for (std::size_t i = 0; i < n_; ++i) v[i] = v[i] + h * s_.f[i];
            return std::nullopt;
        }
        for (std::size_t i = 0; i < n_; ++i) {
            s_.w[i] = v[i] + h * s_.f[i];
            s_.done[i] = !(std::isfinite(q[i]) && std::isfinite(v[i]));
        }
        int it = 0;
        for (;; ++it) {
            eval_.force(t + h2, q, s_.w, s_.f);
            const bool all = residuals(v, h);
            if (all || it >= p_.newton_iterations) break;
            eval_.jacobian(t + h2, q, s_.w, s_.fq, s_.fv);
            for (std::size_t i = 0; i < n_; ++i) {
                if (!s_.done[i]) s_.w[i] = s_.w[i] - s_.r[i] / (1 - h * s_.fv[i] / m_[i]);
            }
        }
        for (std::size_t i = 0; i < n_; ++i) {
            if (!s_.done[i]) {
                return NewtonFailureAt{
                    .lane = i, .step = step + 1, .residual = std::fabs(s_.r[i]), .iterations = it};
            }
            if (std::isfinite(q[i]) && std::isfinite(v[i])) v[i] = s_.w[i];
        }
        return std::nullopt;
    }

    /// runge_kutta() for a diagonal or dense tableau of at most 4 stages: each stage's state in
    /// one pass, the update in one (the same terms: the skipped coefficients are the zero
    /// ones). Whether the tableau was one.
    bool column_rk_of(double t, double* q, double* v) {
        const bool diagonal = rk_shape_ == RkShape::diagonal;
        switch (method_.stages) {
            case 1:
                diagonal ? column_rk<1, true>(t, q, v) : column_rk<1, false>(t, q, v);
                return true;
            case 2:
                diagonal ? column_rk<2, true>(t, q, v) : column_rk<2, false>(t, q, v);
                return true;
            case 3:
                diagonal ? column_rk<3, true>(t, q, v) : column_rk<3, false>(t, q, v);
                return true;
            case 4:
                diagonal ? column_rk<4, true>(t, q, v) : column_rk<4, false>(t, q, v);
                return true;
            default:
                return false;
        }
    }
    template <int S, bool Diagonal>
    void column_rk(double t, double* q, double* v) {
        const double dt = p_.dt;
        double* kq[S];
        double* kv[S];
        for (int i = 0; i < S; ++i)
            kq[i] = &s_.kq[static_cast<std::size_t>(i) * B],
            kv[i] = &s_.kv[static_cast<std::size_t>(i) * B];
        accel(t, q, v, kv[0]);
#pragma GCC unroll 4
        for (int i = 1; i < S; ++i) {
            const double* a = &da_[static_cast<std::size_t>(i * S)];
            double* qs = s_.qs;
            double* vs = kq[i];
            if constexpr (Diagonal) {
                const double ai = a[i - 1];
                const double* kqj = i == 1 ? v : kq[i - 1];
                const double* kvj = kv[i - 1];
                for (std::size_t l = 0; l < n_; ++l)
                    qs[l] = q[l] + ai * kqj[l], vs[l] = v[l] + ai * kvj[l];
            } else {
#if !defined(__clang__)  // GCC; clang (the fuzz build, -O1) vectorises no such loop
#pragma GCC ivdep
#endif
                for (std::size_t l = 0; l < n_; ++l) {
                    double x = q[l], u = v[l];
#pragma GCC unroll 4
                    for (int j = 0; j < i; ++j)
                        x = x + a[j] * (j == 0 ? v[l] : kq[j][l]), u = u + a[j] * kv[j][l];
                    qs[l] = x, vs[l] = u;
                }
            }
            accel(t + c_[static_cast<std::size_t>(i)] * dt, qs, vs, kv[i]);
        }
        double b[S];
        for (int i = 0; i < S; ++i) b[i] = db_[static_cast<std::size_t>(i)];
            // q, v are the block's, kq, kv scratch (no overlap): without ivdep the update loop of
            // 2 S + 2 columns stays scalar (past GCC's alias-check versioning limit)
#if !defined(__clang__)  // GCC; clang (the fuzz build, -O1) vectorises no such loop
#pragma GCC ivdep
#endif
        for (std::size_t l = 0; l < n_; ++l) {
            double x = q[l] + b[0] * v[l], u = v[l] + b[0] * kv[0][l];
#pragma GCC unroll 4
            for (int i = 1; i < S; ++i) x = x + b[i] * kq[i][l], u = u + b[i] * kv[i][l];
            q[l] = x, v[l] = u;
        }
    }

    /// An explicit Runge-Kutta step over columns: stage i's state (zero a_ij skipped), then
    /// its accelerations; the update (zero b_i skipped).
    void runge_kutta(double t, double* q, double* v) {
        const int s = method_.stages;
        const double dt = p_.dt;
        for (int i = 0; i < s; ++i) {
            std::copy_n(q, n_, s_.qs);
            double* kq = &s_.kq[static_cast<std::size_t>(i) * B];
            double* kv = &s_.kv[static_cast<std::size_t>(i) * B];
            std::copy_n(v, n_, kq);
            for (int j = 0; j < i; ++j) {
                const double a = da_[static_cast<std::size_t>(i * s + j)];
                if (a == 0) continue;
                const double* kqj = &s_.kq[static_cast<std::size_t>(j) * B];
                const double* kvj = &s_.kv[static_cast<std::size_t>(j) * B];
                for (std::size_t l = 0; l < n_; ++l)
                    s_.qs[l] = s_.qs[l] + a * kqj[l], kq[l] = kq[l] + a * kvj[l];
            }
            accel(t + c_[static_cast<std::size_t>(i)] * dt, s_.qs, kq, kv);
        }
        for (int i = 0; i < s; ++i) {
            const double b = db_[static_cast<std::size_t>(i)];
            if (b == 0) continue;
            const double* kq = &s_.kq[static_cast<std::size_t>(i) * B];
            const double* kv = &s_.kv[static_cast<std::size_t>(i) * B];
            for (std::size_t l = 0; l < n_; ++l) q[l] = q[l] + b * kq[l], v[l] = v[l] + b * kv[l];
        }
    }

    /// Backward Euler (midpoint = false): w = v + dt a(t + dt, q + dt w, w);
    /// implicit midpoint: w = v + dt a(t + dt/2, q + dt/4 (v + w), (v + w)/2). Newton in w.
    std::optional<NewtonFailureAt> newton(double t, std::int64_t step, double* q, double* v,
                                          bool midpoint) {
        const double dt = p_.dt;
        const double te = midpoint ? t + 0.5 * dt : t + dt;
        // predictor: forward Euler's velocity
        accel(t, q, v, s_.f);
        for (std::size_t i = 0; i < n_; ++i) {
            s_.w[i] = v[i] + dt * s_.f[i];
            s_.done[i] = !(std::isfinite(q[i]) && std::isfinite(v[i]));
            if (!std::isfinite(s_.w[i]) && !s_.done[i]) s_.w[i] = v[i];
        }
        auto stage = [&](std::size_t i) {
            if (midpoint) {
                s_.qs[i] = q[i] + 0.25 * dt * (v[i] + s_.w[i]);
                s_.vs[i] = 0.5 * (v[i] + s_.w[i]);
            } else {
                s_.qs[i] = q[i] + dt * s_.w[i];
                s_.vs[i] = s_.w[i];
            }
        };
        int it = 0;
        for (;; ++it) {
            for (std::size_t i = 0; i < n_; ++i) stage(i);
            eval_.force(te, s_.qs, s_.vs, s_.f);
            const bool all = residuals(v, dt);
            if (trace_ != nullptr && step == 0 && n_ > 0) trace_->push_back(std::fabs(s_.r[0]));
            if (all || it >= p_.newton_iterations) break;
            eval_.jacobian(te, s_.qs, s_.vs, s_.fq, s_.fv);
            for (std::size_t i = 0; i < n_; ++i) {
                if (s_.done[i]) continue;
                const double d = midpoint ? 1 - dt * (0.25 * dt * s_.fq[i] + 0.5 * s_.fv[i]) / m_[i]
                                          : 1 - dt * (dt * s_.fq[i] + s_.fv[i]) / m_[i];
                s_.w[i] = s_.w[i] - s_.r[i] / d;
            }
        }
        for (std::size_t i = 0; i < n_; ++i) {
            if (!s_.done[i]) {
                return NewtonFailureAt{
                    .lane = i, .step = step + 1, .residual = std::fabs(s_.r[i]), .iterations = it};
            }
        }
        for (std::size_t i = 0; i < n_; ++i) {
            if (!(std::isfinite(q[i]) && std::isfinite(v[i]))) continue;
            q[i] = midpoint ? q[i] + 0.5 * dt * (v[i] + s_.w[i]) : q[i] + dt * s_.w[i];
            v[i] = s_.w[i];
        }
        return std::nullopt;
    }

    const ForceMethod& method_;
    ForceEvaluator& eval_;
    const double* m_;
    std::size_t n_;
    ForceStepParams p_;
    Scratch s_;
    std::vector<double> c_, da_, db_;
    std::vector<double>* trace_;
    PresetEvaluator* preset_ = nullptr;  ///< the evaluator when its steps fuse
    RkShape rk_shape_ = RkShape::column;
    bool out_of_range_ = false;
    double drive_[4 * B];            ///< the drive at a step's stage times
    std::vector<double> drive_tab_;  ///< drive_table(): a chunk's cosines, step by step
    std::size_t evals_per_step_ = 0;
};

}  // namespace

std::optional<NewtonFailureAt> advance_force_block(
    const ForceMethod& method, ForceEvaluator& eval, const double* m, std::size_t n, double* q,
    double* v, const ForceStepParams& params, const TileRecorder* rec, std::int64_t* nonfinite_step,
    const core::StopToken* stop, std::vector<double>* trace) {
    auto stepper = std::make_unique<Stepper>(method, eval, m, n, params, trace);
    auto record = [&](std::int64_t s) {
        const std::int64_t rec_step = rec != nullptr ? rec->first_step + s + 1 : 0;
        if (rec != nullptr && rec_step % rec->every == 0) {
            const std::size_t row = static_cast<std::size_t>(rec_step / rec->every);
            std::copy_n(q, n, rec->q + row * rec->stride);
            std::copy_n(v, n, rec->v + row * rec->stride);
        }
    };
    auto one_step = [&](std::int64_t s) -> std::optional<NewtonFailureAt> {
        const std::int64_t step = params.first_step + s;
        const double t = static_cast<double>(step) * params.dt;
        if (auto failure = stepper->step(t, step, q, v)) return failure;
        for (std::size_t i = 0; i < n; ++i) {
            if (nonfinite_step[i] < 0 && !(std::isfinite(q[i]) && std::isfinite(v[i])))
                nonfinite_step[i] = step + 1;
        }
        record(s);
        return std::nullopt;
    };
    // steps of a lanewise preset run in chunks, up to the next stop check or recorded row; a
    // chunk after which a spring is newly non-finite (or that met an argument past the range of
    // a sin or exp kernel) is taken again step by step (the same bits) to name the step
    // the other explicit steps (no Newton) run in chunks too, each step by step() without the
    // per-step scan for non-finite states: a state once non-finite stays so (x + h y), so the
    // chunk's end tells whether a step of it needs naming
    const bool fused = stepper->fused_steps(params.first_step, 0, q, v);
    const bool chunked = fused || stepper->explicit_steps();
    std::vector<double> saved_q, saved_v;
    for (std::int64_t s = 0; s < params.steps;) {
        if (stop != nullptr && s % 256 == 0 && stop->requested()) return std::nullopt;
        std::int64_t chunk = 1;
        if (chunked) {
            chunk = std::min(params.steps - s, 256 - s % 256);
            if (rec != nullptr) {
                const std::int64_t r = (rec->first_step + s + 1) % rec->every;
                chunk = std::min(chunk, (r == 0 ? 0 : rec->every - r) + 1);
            }
        }
        if (chunk > 1) {
            saved_q.assign(q, q + n);
            saved_v.assign(v, v + n);
            if (fused) {
                stepper->fused_steps(params.first_step + s, chunk, q, v);
            } else {
                for (std::int64_t k = s; k < s + chunk; ++k) {
                    const std::int64_t step = params.first_step + k;
                    (void)stepper->step(static_cast<double>(step) * params.dt, step, q, v);
                }
            }
            bool newly_nonfinite = false;
            for (std::size_t i = 0; i < n; ++i)
                newly_nonfinite |=
                    nonfinite_step[i] < 0 && !(std::isfinite(q[i]) && std::isfinite(v[i]));
            if (!newly_nonfinite && !(fused && stepper->out_of_range())) {
                s += chunk;
                record(s - 1);
                continue;
            }
            std::copy(saved_q.begin(), saved_q.end(), q);
            std::copy(saved_v.begin(), saved_v.end(), v);
        }
        for (const std::int64_t end = s + chunk; s < end; ++s)
            if (auto failure = one_step(s)) return failure;
    }
    return std::nullopt;
}

}  // namespace phasespace::sim
