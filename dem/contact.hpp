// Particle contacts: linear spring-dashpot in normal and shear with Coulomb friction; the shear
// spring is incremental, kept in the contact's history and carried with the contact plane.
//   Fn = kn overlap - cn vn  (>= 0),   Fs += -ks vs dt,  |Fs| <= mu Fn,   plus -cs vs,
// with cn = 2 zeta sqrt(m* kn) and cs = 2 zeta sqrt(m* ks), m* = m_i m_j / (m_i + m_j).
//
// The pair laws are inline: the engine runs them once per pair and step, each pair writing
// only its own record (the particles gather the loads afterwards in a fixed order).
#pragma once

#include <cmath>
#include <cstdint>

#include "dem/simd.hpp"
#include "dem/vec3.hpp"

namespace rocklab::dem {

struct ContactProperties {
  double normal_stiffness = 0.0;  // kn, N/m
  double shear_stiffness = 0.0;   // ks, N/m
  double friction = 0.5;          // mu
  double damping_ratio = 0.0;     // zeta, fraction of critical
};

// A candidate pair that no bond joins. A bonded pair's contact lives in its Bond.
struct Contact {
  std::uint32_t i = 0, j = 0;
  Vec3 shear;            // N, shear spring force on j (history)
  Vec3 load;             // N, this step's force on j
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

// The contact law, for the pairs (lanes) where `on` (their surfaces overlap by `overlap` > 0);
// `was` says which touched in the last step (else the shear spring starts from zero). Returns
// the force on j; where not `on` the force, the spring and the energies are zero. Branch-free
// but for the sliding lanes' root.
template <class T, class M>
[[gnu::always_inline]] inline Vec3T<T> ContactForce(Vec3T<T>& shear, const M& was, const M& on, const PairFrameT<T>& f,
                                                     const T& overlap, const PairKinematicsT<T>& k, const ContactProperties& p,
                                                     double dt, PairWorkT<T>& work) {
  const Vec3T<T>& n = f.n;
  const Vec3T<T> zero{};
  Vec3T<T> s = TurnSmall(shear, f.turn);
  s -= Dot(s, n) * n;
  s = Select(was && on, s, zero);
  // Contact point: on the line of centres, in the middle of the overlap.
  const T ai = k.ri - 0.5 * overlap, aj = k.rj - 0.5 * overlap;
  const Vec3T<T> vc = (k.vj - aj * Cross(k.wj, n)) - (k.vi + ai * Cross(k.wi, n));
  const T vn = Dot(vc, n);
  const Vec3T<T> vs = vc - vn * n;
  T fn = p.normal_stiffness * overlap;
  Vec3T<T> dashpot;
  if (p.damping_ratio > 0) {
    const T& root_meff = k.root_mass;
    const T cn = (2 * p.damping_ratio * std::sqrt(p.normal_stiffness)) * root_meff;
    const T cs = (2 * p.damping_ratio * std::sqrt(p.shear_stiffness)) * root_meff;
    fn -= cn * vn;
    dashpot = -cs * vs;
    work.damping += Select(on, (cn * vn * vn + cs * Dot(vs, vs)) * dt, T(0));
  }
  fn = Select(fn < 0, T(0), fn);
  s -= (p.shear_stiffness * dt) * vs;
  const T limit = p.friction * fn;
  const T norm2 = Dot(s, s);
  const M slide = on && norm2 > limit * limit;
  if (Any(slide)) {
    // Sliding: the spring gives way to the Coulomb limit; the excess spring stretch slips.
    const T norm = Sqrt(Select(slide, norm2, T(1)));
    if (p.shear_stiffness > 0) work.friction += Select(slide, limit * (norm - limit) / p.shear_stiffness, T(0));
    s = Select(slide, (limit / norm) * s, s);
  }
  s = Select(on, s, zero);
  work.strain += Select(on, 0.5 * p.normal_stiffness * overlap * overlap +
                                (p.shear_stiffness > 0 ? 0.5 / p.shear_stiffness : 0.0) * Dot(s, s),
                        T(0));
  shear = s;
  return Select(on, fn * n + s + dashpot, zero);
}

// Advances a candidate pair by dt; a pair that does not overlap loses its history.
[[gnu::always_inline]] inline void UpdateContact(Contact& c, const PairKinematics& k, const ContactProperties& p, double dt, PairWork& work) {
  const Vec3 d = k.xj - k.xi;
  const double reach = k.ri + k.rj, d2 = Dot(d, d);
  if (d2 >= reach * reach || d2 <= 0.0) {
    c.touching = false;
    c.shear = {};
    c.load = {};
    return;
  }
  const PairFrameT<double> f = Frame(k, dt);
  c.load = ContactForce(c.shear, c.touching, true, f, reach - f.dist, k, p, dt, work);
  c.touching = true;
}

}  // namespace rocklab::dem
