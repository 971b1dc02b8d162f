// The flat-joint bond of Potyondy (2012), the registry's "flat_joint": two spheres joined by a
// flat disc-shaped interface that is split into elements, each bonded or not, broken element by
// element, so that a partly broken joint still resists rotation and carries compression and
// friction where its faces press together (the parallel bond of dem/bond/parallel_bond.hpp
// either holds everything or reverts to a point contact, which is why it cannot reach a rock's
// ratio of compressive to tensile strength).
//
// Geometry. The interface of the pair (i, j) is a disc of radius R = lambda min(R_i, R_j) normal
// to the line of centres n, centred at c midway across the gap (or overlap). It is cut into N_r
// rings of equal width and each ring into N_alpha equal sectors: element e of ring q and sector
// a spans radii r_a = q R / N_r to r_b = (q + 1) R / N_r and angles a da to (a + 1) da,
// da = 2 pi / N_alpha, so its area and the distance of its centroid from c are
//   A_e = da (r_b^2 - r_a^2) / 2,   rho_e = 2/3 (r_b^3 - r_a^3) / (r_b^2 - r_a^2) sin(da/2) /
//   (da/2),
// and its centroid r_e = rho_e (cos(alpha_e) t + sin(alpha_e) s), alpha_e = (a + 1/2) da, in the
// joint's own in-plane frame (t, s = n x t), carried with the pair's turn each step.
//
// Kinematics. The faces meet at installation (the notional surfaces of the flat joint touch
// whatever the spheres' gap, within the bonding range). Relative to i, j's face moves at the
// element's centroid with u_e' = v_c + (w_j - w_i) x r_e, v_c the relative velocity at c; each
// element keeps its closure g_e (compression positive) and its shear force F_s,e:
//   g_e -= (u_e' . n) dt,   F_s,e = (carried onto the present plane) - k_s A_e (u_e' - (u_e' . n)
//   n) dt,
// with k_n, k_s the stiffnesses per area. Its normal force is F_n,e = k_n A_e g_e while bonded
// (either sign) and max(0, k_n A_e g_e) once not (its faces only push).
//
// Strength. A bonded element breaks
//   in tension when sigma_e = -F_n,e / A_e >= sigma_c,
//   in shear when tau_e = |F_s,e| / A_e >= c + (F_n,e / A_e) tan(phi_b) (and >= 0),
// sigma_c the tensile strength, c the cohesion (the Bond's tau_c), phi_b the friction angle; it
// is unbonded from then on, and an unbonded element slides with |F_s,e| <= mu F_n,e. A share of
// the bonded pairs may be installed as slits, joints of unbonded faces that meet
// (`flat_joint.slit_fraction`, Potyondy 2012's phi_s: slits lower the tensile strength more than
// the compressive one, which their faces still carry), and pairs a little
// further apart than the bonding range may be joined by slits (`flat_joint.slit_range`): joints
// without a bonded element whose faces start as far apart as the spheres' surfaces, so that they
// press and rub (and resist rolling) once the gap closes. A joint breaks for good (a crack the
// scene counts) when its last bonded element breaks; it goes on carrying compression and friction
// through its elements. A joint that never had a bonded element is no bond and never breaks.
//
// Force and moment. The joint's force on j is F = sum_e (F_n,e n + F_s,e), acting at c + r_e,
// so its moment on j about c is M_c = sum_e r_e x (F_n,e n + F_s,e): while every element is
// bonded, a relative rotation theta about an in-plane axis gives a moment k_n theta I_fj with
// I_fj = sum_e A_e (r_e . t_theta)^2 (= N_alpha / 2 sum over rings of A_e rho_e^2 for N_alpha >=
// 3), a twist k_s theta J_fj with J_fj = sum_e A_e rho_e^2. The element forces act at centroids (no
// moment within an element), so I_fj is below the full disc's pi R^4 / 4 by the elements' own
// second moments.
//
// Energy. Each element holds F_n,e^2 / (2 k_n A_e) (bonded, or pressed) + |F_s,e|^2 / (2 k_s A_e);
// slip dissipates mu F_n,e times the slip; an element's break loses what it held beyond what it
// holds unbonded. No dashpot: the scene's local damping acts on the particles.
//
// Storage: per joint the pair, state, load, five single-precision properties, its frame t, the
// bonded elements' mask and the elements' closures and shear forces (4 doubles an element).
#pragma once

#include <cstdint>
#include <vector>

#include "dem/bond/law.hpp"

namespace rocklab::dem {

// The shape of a joint's elements (fractions of R and of pi R^2, the same for every joint).
struct FlatJointElements {
  int count = 0;
  std::vector<double> area;      // A_e / (pi R^2)
  std::vector<double> rho;       // rho_e / R
  std::vector<double> cos, sin;  // of alpha_e
  static FlatJointElements Make(int radial, int angular);
  // I_fj / (pi R^4 / 4) and J_fj / (pi R^4 / 2): the discretised interface's bending and twisting
  // moments over the full disc's.
  double BendingFraction() const;
  double TwistFraction() const;
};

class FlatJointLaw final : public BondLaw {
 public:
  static constexpr int kMaxElements = 32;
  FlatJointLaw(const std::vector<Bond>& bonds, const Particles& p,
               const FlatJointSettings& settings);
  std::string_view name() const override { return "flat_joint"; }
  BondView view() const override {
    return {i_.data(), j_.data(), state_.data(), out_.data(), count_, i_.size()};
  }
  void Advance(const BondStep& step, std::size_t first, std::size_t last, BondWork& work) override;
  BondRecord Get(std::size_t k) const override;
  BrokenBond Break(std::size_t k, const Vec3&) const override { return {break_stress_[k], 0.0}; }
  void Retire(std::size_t k) override { state_[k] |= BondState::kReported; }
  double Energy(const Vec3* x) const override;
  BondSprings Springs(std::size_t k) const override;
  double Stiffest() const override;
  std::size_t MemoryBytes() const override;

  const FlatJointElements& elements() const { return e_; }
  // Joint k's bonded elements, one bit each.
  std::uint32_t bonded(std::size_t k) const { return bonded_[k]; }
  // Bonded elements broken so far, in tension and in shear.
  std::size_t element_breaks(BreakMode mode) const;

 private:
  void AdvanceJoint(const BondStep& step, std::size_t k, BondWork& work);
  // Joint k's element e: its closure and shear force.
  double* Element(std::size_t k) { return &elem_[k * 4 * static_cast<std::size_t>(e_.count)]; }
  const double* Element(std::size_t k) const {
    return &elem_[k * 4 * static_cast<std::size_t>(e_.count)];
  }

  FlatJointElements e_;
  FlatJointSettings s_;
  double tan_phi_ = 0.0;
  std::size_t count_ = 0;
  std::vector<std::uint32_t> i_, j_;
  std::vector<std::uint8_t> state_;
  std::vector<float> out_;
  std::vector<float> kn_, ks_, sigma_c_, cohesion_, radius_, break_stress_;
  std::vector<double> tx_, ty_, tz_;               // the joint's in-plane reference direction t
  std::vector<std::uint32_t> bonded_, installed_;  // bonded elements now and at installation
  std::vector<std::uint32_t> tensile_breaks_, shear_breaks_;  // per joint, element bits
  std::vector<double> elem_;  // per joint: N closures, then N shear forces' x, y, z
};

}  // namespace rocklab::dem
