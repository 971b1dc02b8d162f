// The critical time step of a particle system by Gershgorin's theorem in 6 x 6 blocks. Central
// differences are stable while dt < 2 / w_max, w_max^2 the largest eigenvalue of the mass-scaled
// stiffness D^-1/2 K D^-1/2 (D: each sphere's m, m, m, I, I, I); every eigenvalue of that
// symmetric matrix lies within lambda_max(A_qq) + sum over o of ||A_qo|| of some sphere q's block
// row. A sphere's diagonal block A_qq holds its springs with its partners held still, each in its
// direction: a pair of unit normal n (from q to its partner) whose contact point lies `arm` from
// the centre moves that point by d = u + theta x (arm n) = u - arm [n]x theta, so that
//   normal spring kn:   K_uu += kn n n^T
//   shear spring ks:    K_uu += ks P,  K_ut += -ks arm [n]x,  K_tt += ks arm^2 P    (P = I - n n^T)
//   bending kb, twist kt (on the relative rotation):  K_tt += kb P + kt n n^T.
// The off-diagonal block of a pair, G_q^T S G_o - R over the masses (S the translational springs,
// G the contact point's map of each sphere's motion, R the rotational springs), is bounded by
// Cauchy-Schwarz: ||A_qo|| <= sqrt(c_q c_o) + max(kb, kt) / sqrt(I_q I_o), with
// c = max(kn / m, ks (1 / m + arm^2 / I)) the largest eigenvalue of one sphere's share.
#pragma once

#include <array>

#include "dem/bond/law.hpp"
#include "dem/vec3.hpp"

namespace rocklab::dem {

// A sphere's mass, moment of inertia and the arm from its centre to its contacts.
struct SphereInertia {
  double mass = 0, inertia = 0, arm = 0;
};

// One sphere's block row: its diagonal block and the bound on its off-diagonal blocks.
class SphereStiffness {
 public:
  // A pair in direction n; `partner` is null for a fixed body (a wall).
  void AddPair(const Vec3& n, const SphereInertia& self, const SphereInertia* partner,
               const BondSprings& springs);
  // A pair whose direction is not known: bounds that of every direction.
  void AddAnyDirection(const SphereInertia& self, const SphereInertia* partner,
                       const BondSprings& springs);
  // The row's bound on w^2, 1/s^2 (0: no springs).
  double LargestRate2(double mass, double inertia) const;

 private:
  void AddCoupling(const SphereInertia& self, const SphereInertia* partner,
                   const BondSprings& springs);
  std::array<std::array<double, 6>, 6> k_{};  // [u, theta] x [u, theta], symmetric
  double off_ = 0.0;                          // sum of the off-diagonal blocks' norms, 1/s^2
};

}  // namespace rocklab::dem
