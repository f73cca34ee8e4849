#pragma once
// sin, cos and exp for force laws, written so that a loop over a column vectorises: branch-free
// kernels (a reduction by pi and one polynomial for sin; musl's quadrant polynomials and their
// Cody-Waite reduction for cos, every round always taken; a Taylor polynomial for exp) valid on
// a fast range, and libm past it. The scalar functions and the column ones give the same bits
// for the same argument (the same operations; the build has no FMA contraction), so a spring's
// result does not depend on which path evaluated it. Accuracy against libm:
// tests/sim/elementary_test.cpp (sin at most 2 ulp apart on its sweep, cos and exp 1 ulp).

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "sim/pack.h"

namespace phasespace::sim {

/// |x| up to which sin_kernel/cos_kernel hold (2^19 pi/2, musl's "medium" range is 2^20 pi/2).
inline constexpr double kTrigFastMax = 823549.6;
/// |x| up to which exp_kernel holds (the result and 2^k stay normal).
inline constexpr double kExpFastMax = 708.0;

namespace detail {

/// x rounded to the nearest integer (ties to even), for |x| < 2^51 (T: double or Pack).
template <class T>
inline T round_to_int(T x) {
    constexpr double kShift = 0x1.8p52;
    return (x + kShift) - kShift;
}

/// The bits of a double or of a Pack's lanes, and the integers of both.
typedef std::uint64_t PackBits __attribute__((vector_size(kPackLanes * sizeof(double))));
typedef std::int64_t PackInts __attribute__((vector_size(kPackLanes * sizeof(double))));
inline std::uint64_t to_bits(double x) { return std::bit_cast<std::uint64_t>(x); }
inline PackBits to_bits(Pack x) { return std::bit_cast<PackBits>(x); }
template <class T>
inline T from_bits(std::conditional_t<std::is_same_v<T, double>, std::uint64_t, PackBits> b) {
    if constexpr (std::is_same_v<T, double>) {
        return std::bit_cast<double>(b);
    } else {
        return std::bit_cast<Pack>(b);
    }
}
/// x (an integer value) converted exactly to a 64-bit integer.
inline std::int64_t to_int(double x) { return static_cast<std::int64_t>(x); }
inline PackInts to_int(Pack x) { return __builtin_convertvector(x, PackInts); }
inline std::uint64_t as_unsigned(std::int64_t k) { return static_cast<std::uint64_t>(k); }
inline PackBits as_unsigned(PackInts k) { return std::bit_cast<PackBits>(k); }
/// x in every lane of T.
template <class T>
inline T splat_of(double x) {
    if constexpr (std::is_same_v<T, double>) {
        return x;
    } else {
        return splat(x);
    }
}

/// musl's __sin(x, y, 1) on [-pi/4, pi/4], x + y the reduced argument.
inline double sin_poly(double x, double y) {
    constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                     S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                     S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
    const double z = x * x, w = z * z;
    const double r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    const double v = z * x;
    return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}

/// musl's __cos(x, y) on [-pi/4, pi/4].
inline double cos_poly(double x, double y) {
    constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                     C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                     C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
    const double z = x * x, w = z * z;
    const double r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    const double hz = 0.5 * z, one_minus = 1.0 - hz;
    return one_minus + (((1.0 - one_minus) - hz) + (z * r - x * y));
}

/// sin(x + quadrant pi/2) for |x| <= kTrigFastMax: musl's medium-range reduction (three rounds
/// of pi/2 in 33-bit pieces, good to 118 bits at least), then the polynomial of the quadrant.
inline double sin_quadrant(double x, std::int64_t quadrant) {
    constexpr double kInvPio2 = 6.36619772367581382433e-01, kPio2_1 = 1.57079632673412561417e+00,
                     kPio2_1t = 6.07710050650619224932e-11, kPio2_2 = 6.07710050630396597660e-11,
                     kPio2_2t = 2.02226624879595063154e-21, kPio2_3 = 2.02226624871116645580e-21,
                     kPio2_3t = 8.47842766036889956997e-32;
    const double fn = round_to_int(x * kInvPio2);
    const std::int64_t n = static_cast<std::int64_t>(fn) + quadrant;
    double r = x - fn * kPio2_1;  // exact: fn * kPio2_1 has at most 53 bits
    double w = fn * kPio2_1t;
    // the second and third rounds, which musl takes only after a cancellation, are exact
    // refinements otherwise, so every lane takes them
    double t = r;
    w = fn * kPio2_2;
    r = t - w;
    w = fn * kPio2_2t - ((t - r) - w);
    t = r;
    w = fn * kPio2_3;
    r = t - w;
    w = fn * kPio2_3t - ((t - r) - w);
    const double y0 = r - w;
    const double y1 = (r - y0) - w;
    const double s = sin_poly(y0, y1), c = cos_poly(y0, y1);
    const double value = (n & 1) != 0 ? c : s;
    return (n & 2) != 0 ? -value : value;
}

}  // namespace detail

/// sin(x) for |x| <= kTrigFastMax (vectorisable; no special cases): one reduction by pi,
/// x = n pi + r with r in [-pi/2, pi/2] (Cody-Waite, pi in 33 + 33 + 53 bits, so that n P1 and
/// n P2 are exact and r is kept as y0 + y1), then sin(x) = (-1)^n sin(r) by one odd polynomial
/// r + r^3 P(r^2) of degree 17 (Chebyshev fit of (sin r - r)/r^3, 1.3e-18 relative), its sign
/// set from n's parity in the bits of the rounding sum. About half the operations of the
/// quadrant form (two polynomials and a select): at most 2 ulp from libm (tests/sim). T = Pack:
/// eight arguments, each lane the operations of the double.
template <class T>
inline T sin_kernel(T x) {
    using detail::from_bits, detail::to_bits;
    constexpr double kInvPi = 0x1.45f306dc9c883p-2, kShift = 0x1.8p52;
    constexpr double P1 = 0x1.921fb544p+1, P2 = 0x1.0b4611a6p-33, P3 = 0x1.3198a2e037073p-68;
    constexpr std::uint64_t kSign = 0x8000000000000000;
    const T shifted = x * kInvPi + kShift;  // n in the low bits of its mantissa
    const T fn = shifted - kShift;
    const auto sign = to_bits(shifted) << 63;
    const T r1 = x - fn * P1;  // exact
    const T w = fn * P2;       // exact
    const T r = r1 - w;
    // lo negated (r - nlo keeps the sign of a zero r: sin(-0) = -0)
    const T nlo = fn * P3 - ((r1 - r) - w);
    const T y0 = r - nlo;
    const T y1 = (r - y0) - nlo;
    const T z = y0 * y0;
    T p = detail::splat_of<T>(2.7314447669863995e-15);
    p = -7.643970296798572e-13 + z * p;
    p = 1.6058977312464087e-10 + z * p;
    p = -2.5052107616996182e-08 + z * p;
    p = 2.7557319219163234e-06 + z * p;
    p = -0.00019841269841254974 + z * p;
    p = 0.008333333333333316 + z * p;
    p = -0.16666666666666666 + z * p;
    // sin(y0 + y1) = sin(y0) + y1 cos(y0), cos(y0) ~ 1 - z/2 to the bits y1 reaches
    // sin(r) has the sign of r on [-pi/2, pi/2]: y0's sign on the sum restores a zero's
    // (copysign in bits), then n's parity flips it
    const T s = y0 + ((y0 * z) * p + y1 * (1.0 - 0.5 * z));
    return from_bits<T>(((to_bits(s) & ~kSign) | (to_bits(y0) & kSign)) ^ sign);
}
/// cos(x) for |x| <= kTrigFastMax.
inline double cos_kernel(double x) { return detail::sin_quadrant(x, 1); }

/// exp(x) for |x| <= kExpFastMax: x = k ln2 + r (Cody-Waite, fdlibm's split of ln 2),
/// |r| <= ln2 / 2, exp(r) by its Taylor polynomial to degree 13 (truncation < 1e-18), times 2^k.
/// T = Pack: eight arguments, each lane the operations of the double.
template <class T>
inline T exp_kernel(T x) {
    constexpr double kInvLn2 = 1.44269504088896338700e+00, kLn2Hi = 6.93147180369123816490e-01,
                     kLn2Lo = 1.90821492927058770002e-10;
    const T fk = detail::round_to_int(x * kInvLn2);
    const T hi = x - fk * kLn2Hi, lo = fk * kLn2Lo;
    const T r = hi - lo;
    T p = detail::splat_of<T>(1.0 / 6227020800.0);  // 1/13!
    p = 1.0 / 479001600.0 + r * p;
    p = 1.0 / 39916800.0 + r * p;
    p = 1.0 / 3628800.0 + r * p;
    p = 1.0 / 362880.0 + r * p;
    p = 1.0 / 40320.0 + r * p;
    p = 1.0 / 5040.0 + r * p;
    p = 1.0 / 720.0 + r * p;
    p = 1.0 / 120.0 + r * p;
    p = 1.0 / 24.0 + r * p;
    p = 1.0 / 6.0 + r * p;
    p = 0.5 + r * p;
    // exp(r) - 1 - r = r^2 p, added last so that r keeps its bits
    const T e = 1.0 + (r + (r * r) * p);
    // 2^k: k + 1023 in the exponent field (fk is an integer, its conversion exact)
    const auto k = detail::to_int(fk);
    return e * detail::from_bits<T>(detail::as_unsigned(k + 1023) << 52);
}

/// sin(x): sin_kernel on its range, libm past it (and for NaN, inf).
inline double law_sin(double x) {
    return std::fabs(x) <= kTrigFastMax ? sin_kernel(x) : std::sin(x);
}
/// cos(x): cos_kernel on its range, libm past it.
inline double law_cos(double x) {
    return std::fabs(x) <= kTrigFastMax ? cos_kernel(x) : std::cos(x);
}
/// exp(x): exp_kernel on its range, libm past it.
inline double law_exp(double x) {
    return std::fabs(x) <= kExpFastMax ? exp_kernel(x) : std::exp(x);
}

/// y[i] = law_sin(x[i]) for i < n (x and y may be the same column).
void sin_columns(const double* x, double* y, std::size_t n);
/// y[i] = law_cos(x[i]).
void cos_columns(const double* x, double* y, std::size_t n);
/// y[i] = law_exp(x[i]).
void exp_columns(const double* x, double* y, std::size_t n);

}  // namespace phasespace::sim
