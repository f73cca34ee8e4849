#include "sim/force_step.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace phasespace::sim {
namespace {

constexpr std::size_t B = kForceBlock;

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
        for (int i = 0; i < method.stages; ++i) {
            double ci = 0;
            for (int j = 0; j < i; ++j)
                ci += method.a[static_cast<std::size_t>(i * method.stages + j)];
            c_.push_back(ci);
        }
    }

    /// One step from time t (global step index `step` before it). Returns a failure.
    std::optional<NewtonFailureAt> step(double t, std::int64_t step, double* q, double* v) {
        const double dt = p_.dt;
        switch (method_.kind) {
            case ForceMethod::Kind::runge_kutta:
                runge_kutta(t, q, v);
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
                const double cbrt2 = std::cbrt(2.0);
                const double w1 = 1 / (2 - cbrt2), w0 = -cbrt2 * w1;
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
        eval_.force(t, q, v, a);
        for (std::size_t i = 0; i < n_; ++i) a[i] = a[i] / m_[i];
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

    void runge_kutta(double t, double* q, double* v) {
        const int s = method_.stages;
        const double dt = p_.dt;
        for (int i = 0; i < s; ++i) {
            for (std::size_t l = 0; l < n_; ++l) s_.qs[l] = q[l], s_.vs[l] = v[l];
            for (int j = 0; j < i; ++j) {
                const double a = method_.a[static_cast<std::size_t>(i * s + j)];
                if (a == 0) continue;
                const double* kq = &s_.kq[static_cast<std::size_t>(j) * B];
                const double* kv = &s_.kv[static_cast<std::size_t>(j) * B];
                for (std::size_t l = 0; l < n_; ++l)
                    s_.qs[l] = s_.qs[l] + dt * a * kq[l], s_.vs[l] = s_.vs[l] + dt * a * kv[l];
            }
            double* kq = &s_.kq[static_cast<std::size_t>(i) * B];
            double* kv = &s_.kv[static_cast<std::size_t>(i) * B];
            accel(t + c_[static_cast<std::size_t>(i)] * dt, s_.qs, s_.vs, kv);
            for (std::size_t l = 0; l < n_; ++l) kq[l] = s_.vs[l];
        }
        for (int i = 0; i < s; ++i) {
            const double b = method_.b[static_cast<std::size_t>(i)];
            if (b == 0) continue;
            const double* kq = &s_.kq[static_cast<std::size_t>(i) * B];
            const double* kv = &s_.kv[static_cast<std::size_t>(i) * B];
            for (std::size_t l = 0; l < n_; ++l)
                q[l] = q[l] + dt * b * kq[l], v[l] = v[l] + dt * b * kv[l];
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
    std::vector<double> c_;
    std::vector<double>* trace_;
};

}  // namespace

std::optional<NewtonFailureAt> advance_force_block(
    const ForceMethod& method, ForceEvaluator& eval, const double* m, std::size_t n, double* q,
    double* v, const ForceStepParams& params, const TileRecorder* rec, std::int64_t* nonfinite_step,
    const core::StopToken* stop, std::vector<double>* trace) {
    auto stepper = std::make_unique<Stepper>(method, eval, m, n, params, trace);
    for (std::int64_t s = 0; s < params.steps; ++s) {
        if (stop != nullptr && s % 256 == 0 && stop->requested()) return std::nullopt;
        const std::int64_t step = params.first_step + s;
        const double t = static_cast<double>(step) * params.dt;
        if (auto failure = stepper->step(t, step, q, v)) return failure;
        for (std::size_t i = 0; i < n; ++i) {
            if (nonfinite_step[i] < 0 && !(std::isfinite(q[i]) && std::isfinite(v[i])))
                nonfinite_step[i] = step + 1;
        }
        const std::int64_t rec_step = rec != nullptr ? rec->first_step + s + 1 : 0;
        if (rec != nullptr && rec_step % rec->every == 0) {
            const std::size_t row = static_cast<std::size_t>(rec_step / rec->every);
            std::copy_n(q, n, rec->q + row * rec->stride);
            std::copy_n(v, n, rec->v + row * rec->stride);
        }
    }
    return std::nullopt;
}

}  // namespace phasespace::sim
