#include "dem/parallel_bond.hpp"

#include <algorithm>
#include <numbers>

namespace rocklab::dem {

Bond Bond::Make(std::uint32_t i, std::uint32_t j, double ri, double rj, const Vec3& n, const BondProperties& p) {
  Bond b;
  b.i = i;
  b.j = j;
  b.kn = p.normal_stiffness;
  b.ks = p.shear_stiffness;
  b.sigma_c = p.tensile_strength;
  b.tau_c = p.shear_strength;
  b.radius = p.radius_multiplier * std::min(ri, rj);
  const double r2 = b.radius * b.radius;
  b.area = std::numbers::pi * r2;
  b.inertia = 0.25 * std::numbers::pi * r2 * r2;
  b.polar = 0.5 * std::numbers::pi * r2 * r2;
  b.normal = n;
  return b;
}

double Bond::Energy() const {
  double e = 0.0;
  if (kn > 0) e += 0.5 * (fn * fn / (kn * area) + Dot(ms, ms) / (kn * inertia));
  if (ks > 0) e += 0.5 * (Dot(fs, fs) / (ks * area) + mn * mn / (ks * polar));
  return e;
}

BondLoad UpdateBond(Bond& b, const PairKinematics& k, double dt) {
  BondLoad load;
  if (b.broken != BreakMode::kNone) return load;
  const Vec3 d = k.xj - k.xi;
  const double dist = Norm(d);
  const Vec3 n = (1.0 / dist) * d;
  // The bond centre: midway across the gap (or overlap) between the two surfaces.
  const double gap = dist - k.ri - k.rj;
  const Vec3 c = k.xi + (k.ri + 0.5 * gap) * n;
  // Carry the shear force and bending moment onto the new plane: with the normal's turn, then
  // with the pair's mean spin about the normal.
  const double spin = 0.5 * Dot(k.wi + k.wj, n) * dt;
  b.fs = RotateAbout(RotateBetween(b.fs, b.normal, n), n, spin);
  b.ms = RotateAbout(RotateBetween(b.ms, b.normal, n), n, spin);
  // Drop what the turn left off the plane (round-off).
  b.fs -= Dot(b.fs, n) * n;
  b.ms -= Dot(b.ms, n) * n;
  b.normal = n;
  // Relative motion of j against i at the bond centre.
  const Vec3 vc = (k.vj + Cross(k.wj, c - k.xj)) - (k.vi + Cross(k.wi, c - k.xi));
  const double vn = Dot(vc, n);
  const Vec3 vs = vc - vn * n;
  const Vec3 w = k.wj - k.wi;
  const double wn = Dot(w, n);
  const Vec3 ws = w - wn * n;
  b.fn += b.kn * b.area * (-vn * dt);
  b.fs -= (b.ks * b.area * dt) * vs;
  b.mn -= b.ks * b.polar * wn * dt;
  b.ms -= (b.kn * b.inertia * dt) * ws;
  if (b.TensileStress() >= b.sigma_c) {
    b.broken = BreakMode::kTension;
    return load;
  }
  if (b.ShearStress() >= b.tau_c) {
    b.broken = BreakMode::kShear;
    return load;
  }
  load.force_j = b.fn * n + b.fs;
  const Vec3 couple = b.mn * n + b.ms;
  load.moment_j = couple + Cross(c - k.xj, load.force_j);
  load.moment_i = -couple + Cross(c - k.xi, -load.force_j);
  return load;
}

}  // namespace rocklab::dem
