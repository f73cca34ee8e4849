#pragma once
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sim/scheme.h"

namespace phasespace::sim {

/// An explicit Runge-Kutta tableau: a[i][j] for j < i (row-major s x s), weights b.
struct ButcherTableau {
    int stages = 0;
    std::vector<double> a;  ///< stages x stages, zero on and above the diagonal
    std::vector<double> b;  ///< stages weights

    double at(int i, int j) const { return a[static_cast<std::size_t>(i * stages + j)]; }
};

/// Parses "A-rows:b", the rows of A below the diagonal separated by ';', entries by ',',
/// numbers as decimals or fractions: RK4 is "1/2;0,1/2;0,0,1:1/6,1/3,1/3,1/6", forward Euler
/// ":1". Throws InvalidInput saying what is wrong.
ButcherTableau parse_butcher_tableau(std::string_view spec);

/// The order of accuracy (0 to 4) the tableau's order conditions give, up to 4.
int butcher_order(const ButcherTableau& tableau);

/// The general-force stepping of an explicit RK scheme with this tableau.
ForceMethod runge_kutta_method(const ButcherTableau& tableau);

/// An explicit Runge-Kutta scheme that steps with `tableau` (at most 16 stages), drawn in
/// palette slot `color_slot` (-1: grey).
std::unique_ptr<Scheme> make_explicit_runge_kutta(std::string name, std::string title,
                                                  const ButcherTableau& tableau,
                                                  int color_slot = -1);

}  // namespace phasespace::sim
