#include "dem/parallel_bond.hpp"

#include <algorithm>

namespace rocklab::dem {

Bond Bond::Make(std::uint32_t i, std::uint32_t j, double ri, double rj, const BondProperties& p) {
  Bond b;
  b.i = i;
  b.j = j;
  b.kn = static_cast<float>(p.normal_stiffness);
  b.ks = static_cast<float>(p.shear_stiffness);
  b.sigma_c = static_cast<float>(p.tensile_strength);
  b.tau_c = static_cast<float>(p.shear_strength);
  b.radius = static_cast<float>(p.radius_multiplier * std::min(ri, rj));
  return b;
}

double Bond::Energy(const Vec3& n) const {
  // With I = A R^2 / 4 and J = 2 I: one division per stiffness.
  double e = 0.0;
  const double fn = Fn(n), mn = Mn(n), r2 = double(radius) * radius;
  const Vec3 fs = Fs(n), ms = Ms(n);
  if (kn > 0) e += 0.5 * (fn * fn + 4.0 * Dot(ms, ms) / r2) / (kn * Area());
  if (ks > 0) e += 0.5 * (Dot(fs, fs) + 2.0 * mn * mn / r2) / (ks * Area());
  return e;
}

}  // namespace rocklab::dem
