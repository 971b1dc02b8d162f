#include "dem/sphere_stiffness.hpp"

#include <algorithm>
#include <cmath>

namespace rocklab::dem {

namespace {

// The Jacobi rotation in the (p, q) plane that zeroes a[p][q] of the symmetric a.
void Rotate(double (&a)[6][6], int p, int q) {
  if (a[p][q] == 0) return;
  const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
  const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
  const double c = 1 / std::sqrt(t * t + 1), s = t * c;
  for (int k = 0; k < 6; ++k) {
    const double kp = a[k][p], kq = a[k][q];
    a[k][p] = c * kp - s * kq;
    a[k][q] = s * kp + c * kq;
  }
  for (int k = 0; k < 6; ++k) {
    const double pk = a[p][k], qk = a[q][k];
    a[p][k] = c * pk - s * qk;
    a[q][k] = s * pk + c * qk;
  }
}

}  // namespace

void SphereStiffness::AddPair(const Vec3& n, const SphereInertia& self,
                              const SphereInertia* partner, const BondSprings& springs) {
  const double nv[3] = {n.x, n.y, n.z};
  // [n]x, the cross product's matrix: [n]x v = n x v.
  const double cross[3][3] = {{0, -n.z, n.y}, {n.z, 0, -n.x}, {-n.y, n.x, 0}};
  const double arm = self.arm, ks = springs.shear;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      const double nn = nv[a] * nv[b], p = (a == b ? 1.0 : 0.0) - nn;
      k_[a][b] += springs.normal * nn + ks * p;
      k_[3 + a][3 + b] += ks * arm * arm * p + springs.bending * p + springs.twisting * nn;
      k_[a][3 + b] -= ks * arm * cross[a][b];
      k_[3 + b][a] -= ks * arm * cross[a][b];
    }
  }
  AddCoupling(self, partner, springs);
}

void SphereStiffness::AddAnyDirection(const SphereInertia& self, const SphereInertia* partner,
                                      const BondSprings& springs) {
  // The shear spring's part is ks B^T B with B = [P, -arm [n]x], below 2 ks (P + arm^2 P): so in
  // any direction the pair is under max(kn, 2 ks) on u and 2 ks arm^2 plus the stiffer of its
  // bending and twist on theta.
  const double arm = self.arm;
  for (int a = 0; a < 3; ++a) {
    k_[a][a] += std::max(springs.normal, 2 * springs.shear);
    k_[3 + a][3 + a] += 2 * springs.shear * arm * arm + std::max(springs.bending, springs.twisting);
  }
  AddCoupling(self, partner, springs);
}

void SphereStiffness::AddCoupling(const SphereInertia& self, const SphereInertia* partner,
                                  const BondSprings& springs) {
  if (partner == nullptr) return;
  const auto share = [&springs](const SphereInertia& s) {
    return std::max(springs.normal / s.mass,
                    springs.shear * (1 / s.mass + s.arm * s.arm / s.inertia));
  };
  off_ += std::sqrt(share(self) * share(*partner)) +
          std::max(springs.bending, springs.twisting) / std::sqrt(self.inertia * partner->inertia);
}

// The diagonal block's largest eigenvalue by cyclic Jacobi rotations until its off-diagonal part
// is round-off (the largest diagonal entry plus what is left off it in its row, an upper bound),
// plus the off-diagonal blocks' norms.
double SphereStiffness::LargestRate2(double mass, double inertia) const {
  double a[6][6];
  const double su = 1 / std::sqrt(mass), st = 1 / std::sqrt(inertia);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) a[r][c] = (r < 3 ? su : st) * k_[r][c] * (c < 3 ? su : st);
  }
  double scale = 0;
  for (int r = 0; r < 6; ++r) scale = std::max(scale, std::abs(a[r][r]));
  if (!(scale > 0)) return off_;
  for (int sweep = 0; sweep < 32; ++sweep) {
    double off = 0;
    for (int p = 0; p < 6; ++p) {
      for (int q = p + 1; q < 6; ++q) off = std::max(off, std::abs(a[p][q]));
    }
    if (off <= 1e-15 * scale) break;
    for (int p = 0; p < 6; ++p) {
      for (int q = p + 1; q < 6; ++q) Rotate(a, p, q);
    }
  }
  double most = 0;
  for (int r = 0; r < 6; ++r) {
    double row = a[r][r];
    for (int c = 0; c < 6; ++c) row += c == r ? 0.0 : std::abs(a[r][c]);
    most = std::max(most, row);
  }
  return most + off_;
}

}  // namespace rocklab::dem
