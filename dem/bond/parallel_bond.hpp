// The parallel bond of Potyondy & Cundall (2004), equations (4.4)-(4.6) of the founding thesis.
//
// A bond between spheres i and j is a cylinder of cement of radius R = lambda min(R_i, R_j),
// area A = pi R^2, moments I = pi R^4 / 4 and J = pi R^4 / 2, acting in parallel with the
// particles' contact. Per step, with n the unit normal from i to j, the relative motion at the
// bond centre gives the increments (normal force positive in compression):
//   dFn = kn A dUn,  dFs = -ks A dUs,  dMn = -ks J dtheta_n,  dMs = -kn I dtheta_s,
// dUn the normal approach, dUs the shear displacement, dtheta the relative rotation split
// along and across n. The shear force and bending moment are first carried onto the current
// contact plane (rotated with the normal's change and with the pair's mean spin about it).
// The bond breaks for good when
//   sigma_max = -Fn / A + |Ms| R / I >= sigma_c  (tension, 4.4)  or
//   tau_max = |Fs| / A + |Mn| R / J >= tau_c     (shear, 4.5).
//
// A bond is also its pair's contact (the bonded pair is never a separate candidate), so one pass
// computes both, and after a break it goes on as a plain contact. The engine keeps its bonds in
// a BondStore, one array per quantity, and advances them kLanes at a time (dem/simd.hpp). The
// per-bond properties are single precision (the material's parameters are not known to 7
// digits; among them the root of the pair's reduced mass, for its contact's dashpot), the
// forces, moments and spring histories double; the load each pair hands to its particles in a
// step is single precision (it is summed once and never accumulates): 141 bytes a bond.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <numbers>
#include <vector>

#include "dem/bond/bond.hpp"
#include "dem/bond/law.hpp"
#include "dem/contact.hpp"
#include "dem/simd.hpp"
#include "dem/vec3.hpp"

namespace rocklab::dem {

// The engine's bonds, one array per quantity, padded to whole blocks of kLanes (the padding
// repeats the last bond's pair, broken and marked, so it never acts or touches).
struct BondStore {
  enum State : std::uint8_t {
    kModeBits = BondState::kModeBits,
    kTouching = BondState::kTouching,
    kReported = BondState::kReported,
    kPad = BondState::kPad
  };
  std::vector<std::uint32_t> i, j;
  std::vector<float> kn, ks, sigma_c, tau_c, radius;
  std::vector<float> root_mass;                            // sqrt of the pair's reduced mass
  std::vector<std::uint8_t> state;                         // BreakMode in the low bits, State flags
  std::vector<double> fx, fy, fz, cx, cy, cz, sx, sy, sz;  // force, couple, contact spring (Bond's)
  // This step's load and moments, as OutIndex lays them out.
  std::vector<float> out;
  std::size_t count = 0;  // bonds, without the padding

  // The bonds between particles of masses `mass`; `bonds` is released once its properties are
  // copied, before the forces, springs and loads are allocated (the set-up's memory peak).
  BondStore(std::vector<Bond>&& bonds, const std::vector<double>& mass);
  std::size_t padded() const { return i.size(); }
  BondRecord Get(std::size_t k) const;
  BreakMode Mode(std::size_t k) const { return static_cast<BreakMode>(state[k] & kModeBits); }
  Vec3 Force(std::size_t k) const { return {fx[k], fy[k], fz[k]}; }
  Vec3 Couple(std::size_t k) const { return {cx[k], cy[k], cz[k]}; }
  // Where bond k's component c is in `out`.
  std::size_t Out(std::size_t k, std::size_t c) const { return OutIndex(k, c, padded()); }
  Vec3 Load(std::size_t k) const { return {out[Out(k, 0)], out[Out(k, 1)], out[Out(k, 2)]}; }
  // Asks the memory for the block of bonds from q (a multiple of kLanes) ahead of its update: a
  // cache line holds 8 doubles or 16 floats or indices, so the double arrays' line is fetched
  // every 8 bonds, the others' every 16.
  [[gnu::always_inline]] void Prefetch(std::size_t q) const {
    if (q % 8 == 0) {
      for (const double* a : {fx.data(), fy.data(), fz.data(), cx.data(), cy.data(), cz.data(),
                              sx.data(), sy.data(), sz.data()}) {
        __builtin_prefetch(a + q, 1);
      }
    }
    if (q % 16 == 0) {
      for (const float* a :
           {kn.data(), ks.data(), sigma_c.data(), tau_c.data(), radius.data(), root_mass.data()}) {
        __builtin_prefetch(a + q);
      }
      __builtin_prefetch(i.data() + q);
      __builtin_prefetch(j.data() + q);
      __builtin_prefetch(out.data() + kOutRecord * padded() + q, 1);  // the x of moments on i
    }
    if (q % 64 == 0) __builtin_prefetch(state.data() + q, 1);
    // The block's records of loads and moments.
    const float* o = out.data() + kOutRecord * q;
    for (std::size_t b = 0; b < kOutRecord * kLanes; b += 16) __builtin_prefetch(o + b, 1);
    __builtin_prefetch(o + kOutRecord * kLanes - 1, 1);
  }
  // Forgets a broken bond's force and couple once its break is reported.
  void Retire(std::size_t k);
  std::size_t MemoryBytes() const;
  BondView View() const { return {i.data(), j.data(), state.data(), out.data(), count, padded()}; }
};

// The kLanes pairs' kinematics from the particles' arrays (BondStep's). Their i, in pair order,
// mostly lie within a few particles of the block's first, read then as one run (NearLanes).
[[gnu::always_inline]] inline PairKinematicsT<Lanes> GatherPairs(const BondStep& p,
                                                                 const std::uint32_t* I,
                                                                 const std::uint32_t* J,
                                                                 const float* root_mass) {
  PairKinematicsT<Lanes> k;
  const auto side = [&p](const auto& read, Vec3T<Lanes>& x, Vec3T<Lanes>& v, Vec3T<Lanes>& w,
                         Lanes& r) {
    x = read(p.x);
    v = read(p.v);
    w = read(p.w);
    r = read(p.radius);
  };
  const auto lane_by_lane = [](const std::uint32_t* index) {
    return [index](const auto* a) { return GatherLanes(a, index); };
  };
#if defined(__AVX512F__)
  const NearLanes near(I, p.particles);
  if (near.near) {
    side([&near](const auto* a) { return near.Gather(a); }, k.xi, k.vi, k.wi, k.ri);
  } else {
    side(lane_by_lane(I), k.xi, k.vi, k.wi, k.ri);
  }
#else
  side(lane_by_lane(I), k.xi, k.vi, k.wi, k.ri);
#endif
  side(lane_by_lane(J), k.xj, k.vj, k.wj, k.rj);
  k.root_mass = LoadLanes(root_mass);
  return k;
}

// Advances the kLanes bonded pairs from `q` (a multiple of kLanes) by dt: each bond (while
// intact) and, with `contacts`, its pair's contact (while the surfaces overlap). Sets the
// pairs' loads and moments and, in the step a bond breaks, its mode (its force and couple
// then stay as they were at the break for the engine to read, and no longer act); returns how
// many broke.
template <class ContactLaw>
[[gnu::always_inline]] inline int UpdateBondBlock(BondStore& s, std::size_t q, const BondStep& p,
                                                  PairWorkT<Lanes>& work) {
  using V = Lanes;
  using V3 = Vec3T<Lanes>;
  const ContactProperties& contact = p.contact;
  const bool contacts = p.contacts;
  const double dt = p.dt;
  const PairKinematicsT<V> k = GatherPairs(p, &s.i[q], &s.j[q], &s.root_mass[q]);
  // The lanes' states as small integers, tested and updated in the lanes.
  using Bits = stdx::rebind_simd_t<std::int32_t, Lanes>;
  const Bits bits = stdx::static_simd_cast<Bits>(
      stdx::rebind_simd_t<std::uint8_t, Lanes>(&s.state[q], stdx::element_aligned));
  const auto test = [&bits](int mask) { return stdx::static_simd_cast<Lanes>(bits & mask) != 0; };
  const LaneMask intact = !test(BondStore::kModeBits), was = test(BondStore::kTouching);
  const LaneMask real = contacts ? !test(BondStore::kPad) : LaneMask(false);
  const auto load3 = [q](const std::vector<double>& a, const std::vector<double>& b,
                         const std::vector<double>& c) {
    return V3{V(&a[q], stdx::element_aligned), V(&b[q], stdx::element_aligned),
              V(&c[q], stdx::element_aligned)};
  };
  const auto store3 = [q](const V3& val, std::vector<double>& a, std::vector<double>& b,
                          std::vector<double>& c) {
    StoreLanes(val.x, &a[q]);
    StoreLanes(val.y, &b[q]);
    StoreLanes(val.z, &c[q]);
  };
  const PairFrameT<V> f = Frame(k, dt);
  const V3& n = f.n;
  const V overlap = k.ri + k.rj - f.dist;
  const LaneMask on = real && overlap > 0;
  // The pair's contact, where a lane touches or touched in the last step (in most blocks of a
  // bonded specimen none does: a lane that did not touch holds no spring and gives no load).
  V3 load{};
  if (stdx::any_of(on || was)) {
    V3 shear = load3(s.sx, s.sy, s.sz);
    load = ContactForce<ContactLaw>(shear, was, on, f, overlap, k, contact, dt, work);
    store3(shear, s.sx, s.sy, s.sz);
  }

  // The bond: split along the old plane, carried onto the new one (turned and projected, so
  // that no error accumulates off it).
  const V3 force = load3(s.fx, s.fy, s.fz), couple = load3(s.cx, s.cy, s.cz);
  const V3 n_old = n - Cross(f.turn, n);
  V fn = Dot(force, n_old), mn = Dot(couple, n_old);
  V3 fs = TurnSmall(force - fn * n_old, f.turn), ms = TurnSmall(couple - mn * n_old, f.turn);
  fs -= Dot(fs, n) * n;
  ms -= Dot(ms, n) * n;
  // Relative motion of j against i at the bond centre, midway across the gap or overlap.
  const V ai = 0.5 * (f.dist + k.ri - k.rj), aj = f.dist - ai;
  const V3 vc = (k.vj - aj * Cross(k.wj, n)) - (k.vi + ai * Cross(k.wi, n));
  const V vn = Dot(vc, n);
  const V3 vs = vc - vn * n;
  const V3 rot = k.wj - k.wi;
  const V wn = Dot(rot, n);
  const V3 ws = rot - wn * n;
  const V r = LoadLanes(&s.radius[q]), kn = LoadLanes(&s.kn[q]), ks = LoadLanes(&s.ks[q]);
  const V area = std::numbers::pi * r * r, inertia = 0.25 * area * r * r, polar = 2 * inertia;
  fn -= kn * area * vn * dt;  // compression positive: pushes j away along n
  fs -= (ks * area * dt) * vs;
  mn -= ks * polar * wn * dt;
  ms -= (kn * inertia * dt) * ws;
  const V3 new_force = fn * n + fs, new_couple = mn * n + ms;
  store3(Select(intact, new_force, force), s.fx, s.fy, s.fz);
  store3(Select(intact, new_couple, couple), s.cx, s.cy, s.cz);
  // (4.4) and (4.5) without roots: |Ms| R / I >= sigma_c + Fn / A, |Fs| / A >= tau_c - |Mn| R / J.
  const V inv_r = 1.0 / r, inv_area = std::numbers::inv_pi * inv_r * inv_r,
          arm = 4.0 * inv_area * inv_r;  // R / I = 4 / (pi R^3); R / J = arm / 2
  const V tension = LoadLanes(&s.sigma_c[q]) + fn * inv_area, bend2 = Dot(ms, ms) * arm * arm;
  const V shear_margin = LoadLanes(&s.tau_c[q]) - Abs(mn) * (0.5 * arm),
          slide2 = Dot(fs, fs) * inv_area * inv_area;
  const LaneMask tensile = tension <= 0 || bend2 >= tension * tension;
  const LaneMask sheared = shear_margin <= 0 || slide2 >= shear_margin * shear_margin;
  const LaneMask live = intact && !(tensile || sheared);
  const V3 zero{};
  load += Select(live, new_force, zero);
  const V3 couple_on_j = Select(live, new_couple, zero), lever = Cross(n, load);
  const V3 moment = couple_on_j - aj * lever, moment_i = -1.0 * couple_on_j - ai * lever;
  StoreRecords({moment_i.y, moment_i.z, load.x, load.y, load.z, moment.x, moment.y, moment.z},
               &s.out[kOutRecord * q]);
  StoreLanes(moment_i.x, &s.out[kOutRecord * s.padded() + q]);
  const LaneMask broke = intact && !live;
  const Lanes state =
      stdx::static_simd_cast<Lanes>(bits & ~BondStore::kTouching) +
      Select(on, Lanes(BondStore::kTouching), Lanes(0)) +
      Select(broke,
             Select(tensile, Lanes(double(BreakMode::kTension)), Lanes(double(BreakMode::kShear))),
             Lanes(0));
  stdx::static_simd_cast<stdx::rebind_simd_t<std::uint8_t, Lanes>>(state).copy_to(
      &s.state[q], stdx::element_aligned);
  return stdx::popcount(broke);
}

// The parallel bond as a law of the registry ("parallel"): its BondStore advanced block by block.
class ParallelBondLaw final : public BondLaw {
 public:
  ParallelBondLaw(std::vector<Bond>&& bonds, const std::vector<double>& mass)
      : s_(std::move(bonds), mass) {}
  std::string_view name() const override { return "parallel"; }
  BondView view() const override { return s_.View(); }
  void Advance(const BondStep& step, std::size_t first, std::size_t last, BondWork& work) override;
  BondRecord Get(std::size_t k) const override { return s_.Get(k); }
  BrokenBond Break(std::size_t k, const Vec3& n) const override;
  void Retire(std::size_t k) override { s_.Retire(k); }
  double Energy(const Vec3* x) const override;
  BondSprings Springs(std::size_t k) const override;
  double Stiffest() const override;
  std::size_t MemoryBytes() const override { return s_.MemoryBytes(); }

 private:
  // How far ahead of its update a block of bonds is prefetched: the bond arrays stream from
  // memory at 50,000 spheres, and 18 streams are more than the hardware prefetcher follows
  // (docs/benchmarks.md: 64 to 512 bonds ahead all gave +15-25 %).
  static constexpr std::size_t kPrefetchBonds = 256;
  BondStore s_;
};

}  // namespace rocklab::dem
