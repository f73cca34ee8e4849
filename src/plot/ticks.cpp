#include "plot/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

namespace phasespace::plot {
namespace {

double nice_step(double span, int target) {
    const double raw = span / std::max(1, target);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / mag;
    const double nice = f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10;
    return nice * mag;
}

std::pair<double, double> sane(double lo, double hi) {
    if (!std::isfinite(lo) || !std::isfinite(hi)) return {-1, 1};
    if (lo > hi) std::swap(lo, hi);
    if (hi - lo <= 1e-12 * std::max(std::abs(lo), std::abs(hi)) || hi == lo) {
        const double pad = lo == 0 ? 1 : std::abs(lo) * 0.1;
        return {lo - pad, hi + pad};
    }
    return {lo, hi};
}

std::string minus(std::string s) {
    if (!s.empty() && s[0] == '-') s.replace(0, 1, "\u2212");
    return s;
}

}  // namespace

Ticks nice_ticks(double lo, double hi, int target) {
    std::tie(lo, hi) = sane(lo, hi);
    Ticks t;
    t.step = nice_step(hi - lo, target);
    const double first = std::ceil(lo / t.step - 1e-9) * t.step;
    for (double x = first; x <= hi + t.step * 1e-9; x += t.step) {
        const double snapped = std::abs(x) < t.step * 1e-9 ? 0.0 : x;
        t.values.push_back(snapped);
        if (t.values.size() > 1000) break;
    }
    return t;
}

Ticks log_ticks(double lo, double hi, int max_ticks) {
    Ticks t;
    if (!(lo > 0) || !(hi > lo) || !std::isfinite(hi)) return t;
    const int a = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
    const int b = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
    const int every = std::max(1, (b - a + max_ticks) / max_ticks);
    for (int e = a; e <= b; ++e) {
        if ((e - a) % every == 0) t.values.push_back(std::pow(10.0, e));
    }
    return t;
}

std::pair<double, double> nice_limits(double lo, double hi, int target) {
    std::tie(lo, hi) = sane(lo, hi);
    const double step = nice_step(hi - lo, target);
    return {std::floor(lo / step + 1e-9) * step, std::ceil(hi / step - 1e-9) * step};
}

std::string tick_label(double value, double step) {
    char buf[64];
    const double mag = std::max(std::abs(value), std::abs(step));
    if (value == 0) return "0";
    if (mag >= 1e5 || mag < 1e-3) {
        const int e = static_cast<int>(std::floor(std::log10(std::abs(value))));
        const double mant = value / std::pow(10.0, e);
        const int digits = std::clamp(
            static_cast<int>(std::ceil(-std::log10(step / std::pow(10.0, e)) - 1e-9)), 0, 6);
        std::snprintf(buf, sizeof buf, "%.*f", digits, mant);
        std::string m = buf;
        if (m == "1")
            return minus(std::string(value < 0 ? "-" : "") + "10^{" + std::to_string(e) + "}");
        return minus(m + "\u00d710^{" + minus(std::to_string(e)) + "}");
    }
    const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 10);
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
    return minus(buf);
}

std::string log_tick_label(double value) {
    const int e = static_cast<int>(std::lround(std::log10(value)));
    if (e == 0) return "1";
    if (e == 1) return "10";
    return "10^{" + minus(std::to_string(e)) + "}";
}

}  // namespace phasespace::plot
