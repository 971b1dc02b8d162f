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
  b.normal = n;
  return b;
}

double Bond::Energy() const {
  double e = 0.0;
  if (kn > 0) e += 0.5 * (fn * fn / (kn * Area()) + Dot(ms, ms) / (kn * Inertia()));
  if (ks > 0) e += 0.5 * (Dot(fs, fs) / (ks * Area()) + mn * mn / (ks * Polar()));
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
  // Carry the shear force and bending moment onto the new plane: turned with the normal
  // (n_old x n) and with the pair's mean spin about it, to first order (per-step angles are
  // tiny), then projected onto the plane so that no error accumulates off it.
  const Vec3 turn = Cross(b.normal, n) + (0.5 * Dot(k.wi + k.wj, n) * dt) * n;
  b.fs = TurnSmall(b.fs, turn);
  b.ms = TurnSmall(b.ms, turn);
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
  const double area = b.Area(), inertia = b.Inertia(), polar = 2 * inertia;
  b.fn += b.kn * area * (-vn * dt);
  b.fs -= (b.ks * area * dt) * vs;
  b.mn -= b.ks * polar * wn * dt;
  b.ms -= (b.kn * inertia * dt) * ws;
  if (-b.fn / area + Norm(b.ms) * b.radius / inertia >= b.sigma_c) {
    b.broken = BreakMode::kTension;
    return load;
  }
  if (Norm(b.fs) / area + std::abs(b.mn) * b.radius / polar >= b.tau_c) {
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
