#include "sim/elementary.h"

namespace phasespace::sim {
namespace {

/// y = kernel(x) over the column (vectorised) when every x is in the fast range, otherwise
/// the scalar function lane by lane (the same bits on the fast range); x may be y.
template <class Kernel, class Scalar>
void columns(const double* x, double* y, std::size_t n, double fast_max, Kernel kernel,
             Scalar scalar) {
    bool fast = true;
    for (std::size_t i = 0; i < n; ++i) fast &= std::fabs(x[i]) <= fast_max;
    if (fast) {
        for (std::size_t i = 0; i < n; ++i) y[i] = kernel(x[i]);
    } else {
        for (std::size_t i = 0; i < n; ++i) y[i] = scalar(x[i]);
    }
}

}  // namespace

void sin_columns(const double* x, double* y, std::size_t n) {
    columns(x, y, n, kTrigFastMax, sin_kernel<double>, law_sin);
}

void cos_columns(const double* x, double* y, std::size_t n) {
    columns(x, y, n, kTrigFastMax, cos_kernel, law_cos);
}

void exp_columns(const double* x, double* y, std::size_t n) {
    columns(x, y, n, kExpFastMax, exp_kernel<double>, law_exp);
}

}  // namespace phasespace::sim
