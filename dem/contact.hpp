// Particle contacts: the registry of contact laws (dem/contact/: linear spring-dashpot,
// Hertz-Mindlin), and the contact force every law shares: a law gives the elastic normal force,
// the shear spring's stiffness and the dashpots at an overlap; the shear spring is incremental,
// kept in the contact's history and carried with the contact plane, and Coulomb friction caps it:
//   Fn = F_law(overlap) - cn vn  (>= 0),   Fs += -S_t vs dt,  |Fs| <= mu Fn,   plus -cs vs.
// A scene picks its law by name (`[contact] model`); the engine dispatches once per step
// (WithContactLaw), so each law's force is compiled into the pair loops on its own. Adding a law:
// its header in dem/contact/, one entry in ContactLaws, its tests.
//
// The pair laws are inline: the engine runs them once per pair and step, each pair writing
// only its own record (the particles gather the loads afterwards in a fixed order).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "dem/contact/hertz_mindlin.hpp"
#include "dem/contact/linear.hpp"
#include "dem/contact/pair.hpp"
#include "dem/simd.hpp"
#include "dem/vec3.hpp"

namespace rocklab::dem {

// The contact laws, in the order of ContactProperties::model.
using ContactLaws = std::tuple<LinearContact, HertzMindlinContact>;

// The laws' names, in that order.
std::vector<std::string> ContactLawNames();
// The index of the law of that name; an unknown one is an InputError naming `contact.model`.
int ContactModelIndex(std::string_view name);

// Calls f(Law{}) with the law of index `model`.
template <class F, std::size_t I = 0>
decltype(auto) WithContactLaw(int model, F&& f) {
  if constexpr (I + 1 < std::tuple_size_v<ContactLaws>) {
    if (model != static_cast<int>(I)) return WithContactLaw<F, I + 1>(model, std::forward<F>(f));
  }
  return f(std::tuple_element_t<I, ContactLaws>{});
}

// The contact law, for the pairs (lanes) where `on` (their surfaces overlap by `overlap` > 0);
// `was` says which touched in the last step (else the shear spring starts from zero). Returns
// the force on j; where not `on` the force, the spring and the energies are zero. Branch-free
// but for the sliding lanes' root.
template <class Law, class T, class M>
[[gnu::always_inline]] inline Vec3T<T> ContactForce(Vec3T<T>& shear, const M& was, const M& on,
                                                    const PairFrameT<T>& f, const T& overlap,
                                                    const PairKinematicsT<T>& k,
                                                    const ContactProperties& p, double dt,
                                                    PairWorkT<T>& work) {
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
  // Lanes that do not touch see a small positive overlap (their answer is masked below).
  const T closed = Select(on, overlap, T(1e-30));
  const NormalResponseT<T> law = Law::Response(closed, k.ri * k.rj / (k.ri + k.rj), k.root_mass, p);
  T fn = law.force;
  Vec3T<T> dashpot;
  if (law.damped) {
    // The normal dashpot acts only as far as the contact still pushes (no pull): its work is
    // that of the force it leaves, fn - F_law.
    fn -= law.normal_damping * vn;
    fn = Select(fn < 0, T(0), fn);
    dashpot = -law.shear_damping * vs;
    work.damping +=
        Select(on, ((law.force - fn) * vn + law.shear_damping * Dot(vs, vs)) * dt, T(0));
  }
  fn = Select(fn < 0, T(0), fn);
  s -= (law.shear_stiffness * dt) * vs;
  const T limit = p.friction * fn;
  const T norm2 = Dot(s, s);
  const M slide = on && norm2 > limit * limit;
  if (Any(slide)) {
    // Sliding: the spring gives way to the Coulomb limit; the excess spring stretch slips.
    const T norm = Sqrt(Select(slide, norm2, T(1)));
    work.friction += Select(slide, limit * (norm - limit) * law.shear_compliance, T(0));
    s = Select(slide, (limit / norm) * s, s);
  }
  s = Select(on, s, zero);
  work.strain += Select(on, law.energy + 0.5 * law.shear_compliance * Dot(s, s), T(0));
  shear = s;
  return Select(on, fn * n + s + dashpot, zero);
}

// Advances a candidate pair by dt; a pair that does not overlap loses its history.
template <class Law>
[[gnu::always_inline]] inline void UpdateContact(Contact& c, const PairKinematics& k,
                                                 const ContactProperties& p, double dt,
                                                 PairWork& work) {
  const Vec3 d = k.xj - k.xi;
  const double reach = k.ri + k.rj, d2 = Dot(d, d);
  if (d2 >= reach * reach || d2 <= 0.0) {
    c.touching = false;
    c.shear = {};
    c.load = {};
    return;
  }
  const PairFrameT<double> f = Frame(k, dt);
  c.load = ContactForce<Law>(c.shear, c.touching, true, f, reach - f.dist, k, p, dt, work);
  c.touching = true;
}

}  // namespace rocklab::dem
