#include "dem/packing.hpp"

#include <cmath>

#include "core/error.hpp"
#include "dem/neighbours.hpp"

namespace rocklab::dem {

namespace {

// hcp lattice points of spacing 2r with layers along `axis` (0 x, 1 y, 2 z) inside a box
// centred on the origin of half sizes h; `keep` decides per sphere centre.
template <class Keep>
Particles Hcp(double r, double density, const Vec3& h, int axis, Keep keep) {
  ROCKLAB_CHECK(r > 0, "hcp packing needs a positive radius");
  const double d = 2 * r, row = d * std::sqrt(0.75), layer = d * std::sqrt(2.0 / 3.0);
  // Lattice coordinates (a, b, c): a along the first in-layer axis, b the second, c across.
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double hs[3] = {h.x, h.y, h.z};
  const int na = static_cast<int>(std::ceil(hs[u] / d)) + 1, nb = static_cast<int>(std::ceil(hs[v] / row)) + 1,
            nc = static_cast<int>(std::ceil(hs[axis] / layer)) + 1;
  Particles p;
  for (int c = -nc; c <= nc; ++c) {
    for (int b = -nb; b <= nb; ++b) {
      for (int a = -na; a <= na; ++a) {
        const int parity_c = ((c % 2) + 2) % 2, parity_b = ((b % 2) + 2) % 2;
        double q[3];
        q[u] = (a + 0.5 * parity_b + 0.5 * parity_c) * d;
        q[v] = (b + parity_c / 3.0) * row;
        q[axis] = c * layer;
        const Vec3 x{q[0], q[1], q[2]};
        if (keep(x)) p.Add(x, r, density);
      }
    }
  }
  return p;
}

}  // namespace

Particles HcpDisc(double diameter, double thickness, double r, double density) {
  const double R = 0.5 * diameter, t = 0.5 * thickness;
  return Hcp(r, density, {R, R, t}, 2, [=](const Vec3& x) {
    return x.x * x.x + x.y * x.y <= (R - r) * (R - r) && std::abs(x.z) <= t - r + 1e-12 * r;
  });
}

Particles HcpCylinder(double diameter, double length, double r, double density) {
  const double R = 0.5 * diameter, l = 0.5 * length;
  return Hcp(r, density, {R, l, R}, 1, [=](const Vec3& x) {
    return x.x * x.x + x.z * x.z <= (R - r) * (R - r) && std::abs(x.y) <= l - r + 1e-12 * r;
  });
}

std::vector<Bond> BondNeighbours(const Particles& p, const BondProperties& props, double interlocking_range) {
  double rmin = 1e300;
  for (const double r : p.radius) rmin = std::min(rmin, r);
  NeighbourList list(interlocking_range * rmin + 1e-9 * rmin);
  list.Build(p);
  std::vector<Bond> bonds;
  for (const auto& [i, j] : list.pairs()) {
    const Vec3 d = p.position[j] - p.position[i];
    const double dist = Norm(d);
    const double gap = dist - p.radius[i] - p.radius[j];
    if (gap <= interlocking_range * std::min(p.radius[i], p.radius[j]) + 1e-9 * rmin) {
      bonds.push_back(Bond::Make(i, j, p.radius[i], p.radius[j], (1.0 / dist) * d, props));
    }
  }
  return bonds;
}

}  // namespace rocklab::dem
