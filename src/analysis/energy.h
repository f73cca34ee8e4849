#pragma once
// Energies of the spring m q'' = -k q - c q'.

namespace phasespace::analysis {

/// Mechanical energy m v^2 / 2 + k q^2 / 2 [J].
inline double energy(double m, double k, double q, double v) {
    return 0.5 * m * v * v + 0.5 * k * q * q;
}

/// The quadratic form symplectic Euler (velocity first) conserves exactly when c = 0:
/// m v^2 / 2 + k q^2 / 2 - dt k q v / 2 [J]. Its level sets are the tilted ellipses the
/// scheme's orbits lie on.
inline double symplectic_euler_modified_energy(double m, double k, double dt, double q, double v) {
    return energy(m, k, q, v) - 0.5 * dt * k * q * v;
}

/// The same for symplectic Euler with position first: + dt k q v / 2.
inline double symplectic_euler_q_modified_energy(double m, double k, double dt, double q,
                                                 double v) {
    return energy(m, k, q, v) + 0.5 * dt * k * q * v;
}

}  // namespace phasespace::analysis
