#include "shpb/pochhammer_chree.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>

#include "core/error.hpp"

namespace rocklab::shpb {

namespace {

// J0(sqrt(P)) for P >= 0, I0(sqrt(-P)) for P < 0 (a = 1).
double C0(double P) {
  if (P >= 0) return std::cyl_bessel_j(0.0, std::sqrt(P));
  return std::cyl_bessel_i(0.0, std::sqrt(-P));
}

// J1(sqrt(P))/sqrt(P) for P > 0, I1(sqrt(-P))/sqrt(-P) for P < 0, 1/2 at P = 0.
double S1(double P) {
  const double s = std::sqrt(std::abs(P));
  if (s < 1e-8) return 0.5;
  if (P > 0) return std::cyl_bessel_j(1.0, s) / s;
  return std::cyl_bessel_i(1.0, s) / s;
}

}  // namespace

double PochhammerResidual(double x, double v, double nu) {
  const double w = 2.0 * std::numbers::pi * x;                    // w a / c0
  const double k = w / v;                                         // k a
  const double cl2 = (1.0 + nu) * (1.0 - 2.0 * nu) / (1.0 - nu);  // (c0/cL)^2
  const double cs2 = 2.0 * (1.0 + nu);                            // (c0/cS)^2
  const double P = w * w * cl2 - k * k;
  const double Q = w * w * cs2 - k * k;
  const double k2 = k * k;
  return 2.0 * (Q + k2) * P * S1(P) * S1(Q) - (Q - k2) * (Q - k2) * C0(P) * S1(Q) -
         4.0 * k2 * P * S1(P) * C0(Q);
}

namespace {

// The first mode at (x, v): its wave numbers, the free surface's ratio C of the two potentials'
// strains (eps_z(r) ~ J0(p r) + C J0(q r)), the surface's value, and Lame's constants over E.
struct Mode {
  double w, k2, cl2, P, Q, C, surface, lambda, mu;
  Mode(double x, double v, double nu)
      : w(2.0 * std::numbers::pi * x),
        k2((w / v) * (w / v)),
        cl2((1.0 + nu) * (1.0 - 2.0 * nu) / (1.0 - nu)),
        P(w * w * cl2 - k2),
        Q(w * w * 2.0 * (1.0 + nu) - k2),
        C(2.0 * P * S1(P) / ((k2 - Q) * S1(Q))),
        surface(C0(P) + C * C0(Q)),
        lambda(nu / ((1.0 + nu) * (1.0 - 2.0 * nu))),
        mu(0.5 / (1.0 + nu)) {}
};

}  // namespace

ModeSection PochhammerSection(double x, double v, double nu, double r) {
  if (x < 1e-6) return {1.0, 1.0};
  const Mode m(x, v, nu);
  const auto c0r = [&](double p) { return C0(p * r * r); };  // J0(sqrt(p) r)
  const double strain = (c0r(m.P) + m.C * c0r(m.Q)) / m.surface;
  // eps_z = -k^2 (J0(p r) + C J0(q r)), div u = -(w / cL)^2 J0(p r): sigma_z / E over the surface
  // strain.
  const double stress =
      (m.lambda * m.w * m.w * m.cl2 * c0r(m.P) / m.k2) / m.surface + 2.0 * m.mu * strain;
  return {strain, stress};
}

ModeFactors PochhammerFactors(double x, double v, double nu) {
  if (x < 1e-6) return {1.0, 1.0};
  const Mode m(x, v, nu);
  const double mean = 2.0 * (S1(m.P) + m.C * S1(m.Q));  // 2 integral_0^1 eps_z r dr
  // sigma_z = lambda div u + 2 mu eps_z, div u = -(w / cL)^2 phi: over E eps_z's mean.
  const double stress = 2.0 * m.mu + m.lambda * m.w * m.w * m.cl2 * 2.0 * S1(m.P) / (m.k2 * mean);
  return {mean / m.surface, stress};
}

PhaseVelocityTable::PhaseVelocityTable(double nu, double x_max, double dx)
    : nu_(nu), x_max_(x_max), dx_(dx) {
  ROCKLAB_CHECK(nu > 0.0 && nu < 0.5, "Poisson's ratio must be in (0, 0.5)");
  const auto n = static_cast<std::size_t>(std::ceil(x_max / dx)) + 1;
  v_.resize(n);
  v_[0] = 1.0;
  double prev = 1.0;
  for (std::size_t i = 1; i < n; ++i) {
    const double x = static_cast<double>(i) * dx;
    const auto f = [&](double v) { return PochhammerResidual(x, v, nu); };
    // The branch falls slowly: look just above the previous root first, then downwards in
    // small steps, and take the first sign change (the root nearest the previous one).
    double hi = std::min(1.0, prev + 1e-3);
    double f_hi = f(hi);
    const double step = 2e-4;
    double lo = hi;
    double f_lo = f_hi;
    bool found = false;
    for (int s = 0; s < 2000 && lo > 0.3; ++s) {
      lo = hi - step;
      f_lo = f(lo);
      if ((f_lo <= 0) != (f_hi <= 0)) {
        found = true;
        break;
      }
      hi = lo;
      f_hi = f_lo;
    }
    if (!found) {
      throw core::NumericalError(
          fmt::format("Pochhammer-Chree first mode not found at f a / c0 = {:.4g} (nu = {})", x,
                      nu),
          {});
    }
    for (int it = 0; it < 60 && hi - lo > 1e-13; ++it) {
      const double mid = 0.5 * (lo + hi);
      const double f_mid = f(mid);
      if ((f_mid <= 0) == (f_lo <= 0)) {
        lo = mid;
        f_lo = f_mid;
      } else {
        hi = mid;
      }
    }
    prev = 0.5 * (lo + hi);
    v_[i] = prev;
  }
  force_.assign(n, 1.0);
  force_cutoff_ = x_max;
  for (std::size_t i = 1; i < n; ++i) {
    const double x = static_cast<double>(i) * dx;
    force_[i] = PochhammerFactors(x, v_[i], nu).Force();
    if (!(force_[i] < kMaxForceFactor)) {
      force_cutoff_ = x;
      force_.resize(i + 1);
      break;
    }
  }
}

double PhaseVelocityTable::ForceFactor(double x) const {
  const double u = std::min(std::abs(x), force_cutoff_) / dx_;
  const auto i = std::min(static_cast<std::size_t>(u), force_.size() - 1);
  if (i + 1 >= force_.size()) return force_.back();
  const double t = u - static_cast<double>(i);
  return force_[i] + t * (force_[i + 1] - force_[i]);
}

std::shared_ptr<const PhaseVelocityTable> PhaseVelocityTable::Shared(double nu) {
  static std::mutex mutex;
  static std::map<double, std::shared_ptr<const PhaseVelocityTable>> tables;
  std::lock_guard lock(mutex);
  auto& table = tables[nu];
  if (!table) table = std::make_shared<const PhaseVelocityTable>(nu);
  return table;
}

double PhaseVelocityTable::min() const { return *std::min_element(v_.begin(), v_.end()); }

double PhaseVelocityTable::operator()(double x) const {
  x = std::abs(x);
  if (x >= x_max_) return v_.back();
  const double u = x / dx_;
  const auto i = static_cast<std::size_t>(u);
  if (i + 1 >= v_.size()) return v_.back();
  // Cubic (Catmull-Rom) interpolation between table points; linear at the ends.
  const double t = u - static_cast<double>(i);
  if (i == 0 || i + 2 >= v_.size()) return v_[i] + t * (v_[i + 1] - v_[i]);
  const double p0 = v_[i - 1], p1 = v_[i], p2 = v_[i + 1], p3 = v_[i + 2];
  return p1 +
         0.5 * t * (p2 - p0 + t * (2 * p0 - 5 * p1 + 4 * p2 - p3 + t * (3 * (p1 - p2) + p3 - p0)));
}

}  // namespace rocklab::shpb
