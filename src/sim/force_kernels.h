#pragma once
// The presets' evaluator (sim/force.cpp makes it, sim/force_step.cpp steps with it): each
// preset's acceleration a = f / m as one inline expression per spring over coefficient columns
// computed once per bind (-k/m, c/m, beta/m, ...), so that the stepper fuses a whole step of a
// block into one loop the compiler vectorises. Internal to the sim layer.

#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>

#include "sim/elementary.h"
#include "sim/force.h"
#include "sim/pack.h"

namespace phasespace::sim {

/// A preset's force, derivatives and acceleration over blocks of springs.
class PresetEvaluator final : public ForceEvaluator {
  public:
    PresetEvaluator(ForcePreset preset, bool drive) : preset_(preset), drive_(drive) {}

    void bind(const ForceColumns& columns, std::size_t n) override;
    void force(double t, const double* q, const double* v, double* f) override;
    void jacobian(double t, const double* q, const double* v, double* fq, double* fv) override;
    void acceleration(double t, const double* q, const double* v, const double* m, std::size_t n,
                      double* a) override;

    ForcePreset preset() const { return preset_; }
    bool drive() const { return drive_; }
    /// Whether a step's accelerations are all inline arithmetic (no sin, exp of the state):
    /// the presets the stepper fuses.
    bool lanewise() const {
        return preset_ == ForcePreset::linear || preset_ == ForcePreset::duffing ||
               preset_ == ForcePreset::van_der_pol;
    }

    /// Whether the acceleration is inline arithmetic and one sin or exp of the state whose
    /// vectorised kernel holds on its fast range (pendulum, morse): fused with a range check.
    bool kernel_lanes() const {
        return preset_ == ForcePreset::pendulum || preset_ == ForcePreset::morse;
    }

    /// lane() for the presets kernel_lanes() names; `outside` += 1 when the argument of sin or
    /// exp is past the kernel's range (the value is then not the law's: the caller retakes the
    /// step by the column path, which is exact everywhere and the same bits on the range).
    /// T = Pack (O = Pack, lane by lane): the eight springs from i, the operations of the double.
    template <ForcePreset P, class T, class O>
    T lane_checked(std::size_t i, T q, T v, O& outside) const {
        if constexpr (P == ForcePreset::pendulum) {
            outside = outside + out_of(q, kTrigFastMax);
            // sin_kernel is finite arithmetic for any finite q (no conversion): no select
            return -at<T>(p0_, i) * sin_kernel(q) - at<T>(g_, i) * v;
        } else {
            const T x = -at<T>(p1_, i) * q;
            outside = outside + out_of(x, kExpFastMax);
            const T e = exp_kernel(within(x, kExpFastMax));
            return -at<T>(p0_, i) * e * (1 - e) - at<T>(g_, i) * v;
        }
    }

    /// 1 where |x| > max or x is NaN, else 0 (lane by lane for a Pack).
    static double out_of(double x, double max) { return std::fabs(x) <= max ? 0.0 : 1.0; }
    static Pack out_of(Pack x, double max) {
        return abs_of(x) <= splat(max) ? splat(0.0) : splat(1.0);
    }
    /// x where |x| <= max, else 0 (lane by lane for a Pack).
    static double within(double x, double max) { return std::fabs(x) <= max ? x : 0.0; }
    static Pack within(Pack x, double max) { return abs_of(x) <= splat(max) ? x : Pack{}; }
    /// |x| lane by lane (the sign bit cleared, as fabs).
    static Pack abs_of(Pack x) {
        return detail::from_bits<Pack>(detail::to_bits(x) & 0x7fffffffffffffff);
    }

    /// The drive's acceleration F0 cos(Omega t) / m of the bound springs at time t into d.
    void drive_at(double t, double* d);
    /// Whether the law has a drive whose Omega is the same for every bound spring: drive_at()
    /// is then drive_amplitude(i) * law_cos(drive_omega() * t), the same bits.
    bool uniform_drive() const { return drive_ && uniform_omega_ && n_ > 0; }
    /// The Omega of a uniform drive: drive_at()'s cosine at t is law_cos(drive_omega() * t).
    double drive_omega() const { return omega_[0]; }
    /// Spring i's F0 / m (T = Pack: springs i .. i + 7's).
    template <class T = double>
    T drive_amplitude(std::size_t i) const {
        return at<T>(f0_, i);
    }

    /// Spring i's acceleration but the drive, for the presets lanewise() names; T = Pack: the
    /// eight springs from i, lane by lane the same operations.
    template <ForcePreset P, class T>
    T lane(std::size_t i, T q, T v) const {
        const T nk = at<T>(nk_, i), g = at<T>(g_, i);
        if constexpr (P == ForcePreset::duffing) {
            return nk * q - g * v - at<T>(p0_, i) * (q * q * q);
        } else if constexpr (P == ForcePreset::van_der_pol) {
            return at<T>(p0_, i) * (1 - q * q) * v + nk * q - g * v;
        } else {
            return nk * q - g * v;
        }
    }

    /// a[i] (T = double) or the pack a[i .. i + 7] (T = Pack).
    template <class T>
    static T at(const double* a, std::size_t i) {
        if constexpr (std::is_same_v<T, double>) {
            return a[i];
        } else {
            T x;
            std::memcpy(&x, a + i, sizeof x);
            return x;
        }
    }

  private:
    ForcePreset preset_;
    bool drive_;
    ForceColumns c_;
    std::size_t n_ = 0;
    // a = f / m's coefficients: -k/m, c/m; beta/m (duffing), mu/m (van der Pol), g/L
    // (pendulum), 2 D a/m (morse); morse's a; F0/m, Omega (drive)
    double nk_[kForceBlock], g_[kForceBlock], p0_[kForceBlock], p1_[kForceBlock], f0_[kForceBlock],
        omega_[kForceBlock], scratch_[kForceBlock];
    bool uniform_omega_ = false;  ///< every bound spring has the same Omega
};

}  // namespace phasespace::sim
