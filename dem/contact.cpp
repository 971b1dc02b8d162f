#include "dem/contact.hpp"

#include <cmath>

namespace rocklab::dem {

ContactResult UpdateContact(Contact& c, const PairKinematics& k, double mi, double mj, const ContactProperties& p,
                            double dt) {
  ContactResult out;
  const Vec3 d = k.xj - k.xi;
  const double reach = k.ri + k.rj, d2 = Dot(d, d);
  if (d2 >= reach * reach || d2 <= 0.0) {
    c.touching = false;
    c.fs = {};
    return out;
  }
  const double dist = std::sqrt(d2);
  const double overlap = reach - dist;
  if (overlap <= 0.0) {
    c.touching = false;
    c.fs = {};
    return out;
  }
  const Vec3 n = (1.0 / dist) * d;
  if (c.touching) {
    c.fs = TurnSmall(c.fs, Cross(c.normal, n) + (0.5 * Dot(k.wi + k.wj, n) * dt) * n);
    c.fs -= Dot(c.fs, n) * n;
  } else {
    c.fs = {};
  }
  c.touching = true;
  c.normal = n;
  // Contact point: on the line of centres, inside the overlap.
  const Vec3 cp = k.xi + (k.ri - 0.5 * overlap) * n;
  const Vec3 vc = (k.vj + Cross(k.wj, cp - k.xj)) - (k.vi + Cross(k.wi, cp - k.xi));
  const double vn = Dot(vc, n);
  const Vec3 vs = vc - vn * n;
  const double meff = mi * mj / (mi + mj);
  const double cn = 2 * p.damping_ratio * std::sqrt(meff * p.normal_stiffness);
  const double cs = 2 * p.damping_ratio * std::sqrt(meff * p.shear_stiffness);
  const double spring_n = p.normal_stiffness * overlap;
  double fn = spring_n - cn * vn;
  if (fn < 0) fn = 0;
  c.fs -= (p.shear_stiffness * dt) * vs;
  const double limit = p.friction * fn;
  const double fs_norm = Norm(c.fs);
  if (fs_norm > limit) {
    // Sliding: the spring gives way to the Coulomb limit; the excess spring stretch slips.
    if (p.shear_stiffness > 0) out.friction_work = limit * (fs_norm - limit) / p.shear_stiffness;
    c.fs = fs_norm > 0 ? (limit / fs_norm) * c.fs : Vec3{};
  }
  const Vec3 shear = c.fs - cs * vs;
  out.damping_work = (cn * vn * vn + cs * Dot(vs, vs)) * dt;
  out.load.force_j = fn * n + shear;
  out.load.moment_j = Cross(cp - k.xj, out.load.force_j);
  out.load.moment_i = Cross(cp - k.xi, -out.load.force_j);
  out.strain_energy = 0.5 * p.normal_stiffness * overlap * overlap +
                      (p.shear_stiffness > 0 ? 0.5 * Dot(c.fs, c.fs) / p.shear_stiffness : 0.0);
  return out;
}

}  // namespace rocklab::dem
