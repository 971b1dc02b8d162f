// What every contact law shares: the pair's kinematics, its frame, the energy book of a step and
// the law's answer at an overlap (dem/contact.hpp composes them into the contact force).
#pragma once

#include <cmath>
#include <cstdint>

#include "dem/simd.hpp"
#include "dem/vec3.hpp"

namespace rocklab::dem {

// What a contact law needs of the scene: `model` picks the law (its index in ContactLaws,
// dem/contact.hpp); each law reads its own fields.
struct ContactProperties {
  double normal_stiffness = 0.0;  // kn, N/m (linear)
  double shear_stiffness = 0.0;   // ks, N/m (linear)
  double friction = 0.5;          // mu
  double damping_ratio = 0.0;     // zeta, fraction of critical (linear)
  int model = 0;                  // index of the law in ContactLaws (0: linear)
  double youngs_modulus = 0.0;    // Pa, E of the particles' material (hertz_mindlin)
  double poisson_ratio = 0.25;    // nu (hertz_mindlin)
  double restitution = 1.0;  // e, normal coefficient of restitution (hertz_mindlin; 1: no damping)
};

// A candidate pair that no bond joins. A bonded pair's contact lives in its Bond.
struct Contact {
  std::uint32_t i = 0, j = 0;
  Vec3 shear;  // N, shear spring force on j (history)
  Vec3 load;   // N, this step's force on j
  bool touching = false;
};

// What a pair law needs of its two particles (T: double for one pair, Lanes for a block).
template <class T>
struct PairKinematicsT {
  Vec3T<T> xi, xj, vi, vj, wi, wj;
  T ri = 0, rj = 0;
  T root_mass = 0;  // kg^0.5, sqrt(m*) of the reduced mass m* = m_i m_j / (m_i + m_j)
};
using PairKinematics = PairKinematicsT<double>;

// Energy a pair holds and dissipates in a step, J.
template <class T>
struct PairWorkT {
  T strain = 0.0, friction = 0.0, damping = 0.0;
};
using PairWork = PairWorkT<double>;

// The line of centres of a pair: unit normal i to j, distance, and the turn of the normal in the
// last step, dt (n x (vj - vi)) / dist plus the pair's mean spin about n: the small rotation that
// carries the pair's springs onto the present plane (first order; the angles per step are below
// 1e-4 rad). The positions moved by dt v in the last step, so the old normal is the line of
// x - dt v, whose turn this is to first order.
template <class T>
struct PairFrameT {
  Vec3T<T> n, turn;
  T dist = 0;
};

template <class T>
[[gnu::always_inline]] inline PairFrameT<T> Frame(const PairKinematicsT<T>& k, double dt) {
  PairFrameT<T> f;
  const Vec3T<T> d = k.xj - k.xi;
  f.dist = Sqrt(Dot(d, d));
  const T inv = 1.0 / f.dist;
  f.n = inv * d;
  f.turn = (dt * inv) * Cross(f.n, k.vj - k.vi) + (0.5 * dt * Dot(k.wi + k.wj, f.n)) * f.n;
  return f;
}

// A contact law's answer at an overlap: the elastic normal force, the shear spring's stiffness
// and its inverse (0 where it has none), the normal spring's energy, and whether there are
// dashpots, with their coefficients (N s/m) (T: double or Lanes).
template <class T>
struct NormalResponseT {
  T force = 0, shear_stiffness = 0, shear_compliance = 0, energy = 0;
  bool damped = false;
  T normal_damping = 0, shear_damping = 0;
};

}  // namespace rocklab::dem
