#include "dem/bond/flat_joint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace rocklab::dem {

FlatJointElements FlatJointElements::Make(int radial, int angular) {
  if (radial < 1 || angular < 3 || radial * angular > FlatJointLaw::kMaxElements) {
    throw core::InputError(core::Error{
        core::Location{{}, 0, 0, "flat_joint"},
        fmt::format("{} rings of {} sectors", radial, angular),
        fmt::format("radial_elements >= 1 and angular_elements >= 3 (a joint must resist bending "
                    "about any axis), at most {} elements in all",
                    FlatJointLaw::kMaxElements)});
  }
  FlatJointElements e;
  e.count = radial * angular;
  const double da = 2 * std::numbers::pi / angular;
  for (int q = 0; q < radial; ++q) {
    const double ra = double(q) / radial, rb = double(q + 1) / radial;
    for (int a = 0; a < angular; ++a) {
      const double alpha = (a + 0.5) * da;
      e.area.push_back(0.5 * da * (rb * rb - ra * ra) / std::numbers::pi);
      e.rho.push_back(2.0 / 3.0 * (rb * rb * rb - ra * ra * ra) / (rb * rb - ra * ra) *
                      std::sin(0.5 * da) / (0.5 * da));
      e.cos.push_back(std::cos(alpha));
      e.sin.push_back(std::sin(alpha));
    }
  }
  return e;
}

double FlatJointElements::BendingFraction() const {
  // About t: sum A_e (rho_e cos alpha_e)^2 in units of pi R^4, over pi R^4 / 4.
  double i = 0;
  for (int e = 0; e < count; ++e) i += area[e] * rho[e] * rho[e] * cos[e] * cos[e];
  return 4 * i;
}

double FlatJointElements::TwistFraction() const {
  double j = 0;
  for (int e = 0; e < count; ++e) j += area[e] * rho[e] * rho[e];
  return 2 * j;
}

namespace {

// A unit vector normal to n.
Vec3 Across(const Vec3& n) {
  const Vec3 a = std::abs(n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 t = a - Dot(a, n) * n;
  return (1.0 / Norm(t)) * t;
}

}  // namespace

FlatJointLaw::FlatJointLaw(const std::vector<Bond>& bonds, const Particles& p,
                           const FlatJointSettings& settings)
    : e_(FlatJointElements::Make(settings.radial_elements, settings.angular_elements)),
      s_(settings),
      tan_phi_(std::tan(settings.friction_angle)),
      count_(bonds.size()) {
  const std::size_t n = count_ == 0 ? 0 : (count_ + kLanes - 1) / kLanes * kLanes;
  const auto ne = static_cast<std::size_t>(e_.count);
  const std::uint32_t all = e_.count == 32 ? 0xffffffffu : (1u << e_.count) - 1;
  const core::Rng root(settings.seed);
  for (std::size_t k = 0; k < n; ++k) {
    const Bond& b = bonds[std::min(k, count_ - 1)];
    i_.push_back(b.i);
    j_.push_back(b.j);
    kn_.push_back(b.kn);
    ks_.push_back(b.ks);
    sigma_c_.push_back(b.sigma_c);
    cohesion_.push_back(b.tau_c);
    radius_.push_back(b.radius);
    const Vec3 d = p.position[b.j] - p.position[b.i];
    const Vec3 t = Across((1.0 / Norm(d)) * d);
    tx_.push_back(t.x);
    ty_.push_back(t.y);
    tz_.push_back(t.z);
    // A share of the bonded pairs is installed as slits: their faces meet, unbonded.
    const bool slit =
        b.slit || (settings.slit_fraction > 0 && k < count_ &&
                   root.Stream("flat_joint.slit", k).Uniform() < settings.slit_fraction);
    const std::uint32_t mask = k < count_ && b.broken == BreakMode::kNone && !slit ? all : 0;
    bonded_.push_back(mask);
    installed_.push_back(mask);
    std::uint8_t st = 0;
    if (k >= count_) {
      st = static_cast<std::uint8_t>(BreakMode::kTension) | BondState::kReported | BondState::kPad;
    } else if (b.broken != BreakMode::kNone) {
      st = static_cast<std::uint8_t>(b.broken) | BondState::kReported;
    }
    state_.push_back(st);
  }
  break_stress_.assign(n, 0.0f);
  tensile_breaks_.assign(n, 0);
  shear_breaks_.assign(n, 0);
  // Bonded faces meet at installation; a slit's stand open by the surfaces' gap.
  elem_.assign(n * 4 * ne, 0.0);
  for (std::size_t k = 0; k < count_; ++k) {
    if (bonds[k].slit) std::fill_n(Element(k), ne, -double(bonds[k].gap));
  }
  out_.assign(kOutParts * n, 0.0f);
}

void FlatJointLaw::Advance(const BondStep& step, std::size_t first, std::size_t last,
                           BondWork& work) {
  const std::size_t end = std::min(last * kLanes, count_);
  for (std::size_t k = first * kLanes; k < end; ++k) AdvanceJoint(step, k, work);
}

// An unbonded element (or one that broke this step, whose energy just before was `lost` >= 0):
// no tension, and its shear spring gives way to the Coulomb limit, the excess stretch slipping at
// the limit (friction work); a break books the energy it released.
[[gnu::always_inline]] inline void Frictional(double mu, double kna, double ksa, double lost,
                                              double& fn, Vec3& fs, BondWork& work) {
  fn = std::max(0.0, fn);
  const double limit = mu * fn, norm2 = Dot(fs, fs);
  if (norm2 > limit * limit) {
    const double norm = std::sqrt(norm2);
    if (lost < 0 && ksa > 0) work.friction += limit * (norm - limit) / ksa;
    fs = (norm > 0 ? limit / norm : 0.0) * fs;
  }
  if (lost >= 0)
    work.broken += lost - (0.5 * fn * fn / kna + (ksa > 0 ? 0.5 * Dot(fs, fs) / ksa : 0.0));
}

void FlatJointLaw::AdvanceJoint(const BondStep& step, std::size_t k, BondWork& work) {
  const std::uint32_t bi = i_[k], bj = j_[k];
  const double dt = step.dt;
  const Vec3 &xi = step.x[bi], &xj = step.x[bj], &vi = step.v[bi], &vj = step.v[bj],
             &wi = step.w[bi], &wj = step.w[bj];
  const double ri = step.radius[bi], rj = step.radius[bj];
  const Vec3 d = xj - xi;
  const double dist = Norm(d);
  const Vec3 n = (1.0 / dist) * d;
  // The turn that carries the joint's springs and frame onto the present plane (dem/contact.hpp).
  const Vec3 turn = (dt / dist) * Cross(n, vj - vi) + (0.5 * dt * Dot(wi + wj, n)) * n;
  Vec3 t = TurnSmall(Vec3{tx_[k], ty_[k], tz_[k]}, turn);
  t -= Dot(t, n) * n;
  t = (1.0 / Norm(t)) * t;
  tx_[k] = t.x, ty_[k] = t.y, tz_[k] = t.z;
  const Vec3 s = Cross(n, t);
  const double ai = 0.5 * (dist + ri - rj), aj = dist - ai;
  const Vec3 vc = (vj - aj * Cross(wj, n)) - (vi + ai * Cross(wi, n));
  const Vec3 rot = wj - wi;
  const double big_r = radius_[k], disc = std::numbers::pi * big_r * big_r;
  const double kn = kn_[k], ks = ks_[k], sigma_c = sigma_c_[k], cohesion = cohesion_[k],
               mu = s_.residual_friction;
  const auto ne = static_cast<std::size_t>(e_.count);
  double* g = Element(k);
  double *fx = g + ne, *fy = g + 2 * ne, *fz = g + 3 * ne;
  std::uint32_t mask = bonded_[k];
  const std::uint32_t before = mask;
  Vec3 force, moment;
  bool touching = false;
  for (std::size_t e = 0; e < ne; ++e) {
    const Vec3 re = (e_.rho[e] * big_r) * (e_.cos[e] * t + e_.sin[e] * s);
    const Vec3 ve = vc + Cross(rot, re);
    const double vn = Dot(ve, n);
    const double area = e_.area[e] * disc, kna = kn * area, ksa = ks * area;
    const double gap = g[e] - vn * dt;
    Vec3 fs = TurnSmall(Vec3{fx[e], fy[e], fz[e]}, turn);
    fs -= Dot(fs, n) * n;
    fs -= (ksa * dt) * (ve - vn * n);
    double fn = kna * gap;
    const std::uint32_t bit = 1u << e;
    double lost = -1.0;  // the element's energy just before its break, if it broke now
    if (mask & bit) {
      const double sigma = -fn / area, tau = Norm(fs) / area;
      const double strength = std::max(0.0, cohesion + fn / area * tan_phi_);
      if (sigma >= sigma_c || tau >= strength) {
        lost = 0.5 * fn * fn / kna + (ksa > 0 ? 0.5 * Dot(fs, fs) / ksa : 0.0);
        mask &= ~bit;
        const bool tensile = sigma >= sigma_c;
        (tensile ? tensile_breaks_ : shear_breaks_)[k] |= bit;
        break_stress_[k] = static_cast<float>(tensile ? sigma : tau);
        if (mask == 0)
          state_[k] =
              static_cast<std::uint8_t>((state_[k] & ~BondState::kModeBits) | (tensile ? 1 : 2));
      }
    }
    if (!(mask & bit)) Frictional(mu, kna, ksa, lost, fn, fs, work);
    touching |= gap > 0;
    g[e] = gap;
    fx[e] = fs.x, fy[e] = fs.y, fz[e] = fs.z;
    const Vec3 fe = fn * n + fs;
    force += fe;
    moment += Cross(re, fe);
  }
  bonded_[k] = mask;
  if (before != 0 && mask == 0) ++work.broke;
  const Vec3 lever = Cross(n, force), on_j = moment - aj * lever, on_i = -1.0 * moment - ai * lever;
  const double parts[kOutParts] = {force.x, force.y, force.z, on_j.x, on_j.y,
                                   on_j.z,  on_i.x,  on_i.y,  on_i.z};
  for (std::size_t c = 0; c < kOutParts; ++c)
    out_[OutIndex(k, c, i_.size())] = static_cast<float>(parts[c]);
  state_[k] = static_cast<std::uint8_t>((state_[k] & ~BondState::kTouching) |
                                        (touching ? BondState::kTouching : 0));
}

BondRecord FlatJointLaw::Get(std::size_t k) const {
  BondRecord b;
  b.i = i_[k];
  b.j = j_[k];
  b.kn = kn_[k];
  b.ks = ks_[k];
  b.sigma_c = sigma_c_[k];
  b.tau_c = cohesion_[k];
  b.radius = radius_[k];
  b.broken = static_cast<BreakMode>(state_[k] & BondState::kModeBits);
  b.slit = installed_[k] == 0;
  b.touching = (state_[k] & BondState::kTouching) != 0;
  const BondView v = view();
  b.load = v.Load(k);
  b.force = b.load;
  return b;
}

double FlatJointLaw::Energy(const Vec3*) const {
  const auto ne = static_cast<std::size_t>(e_.count);
  double total = 0.0;
#pragma omp parallel for if (count_ > 4096) schedule(static) reduction(+ : total)
  for (std::size_t k = 0; k < count_; ++k) {
    const double disc = std::numbers::pi * double(radius_[k]) * radius_[k];
    const double* g = Element(k);
    for (std::size_t e = 0; e < ne; ++e) {
      const double area = e_.area[e] * disc, kna = kn_[k] * area, ksa = ks_[k] * area;
      const double fn = kna * g[e];
      if ((bonded_[k] >> e & 1u) || fn > 0) total += 0.5 * fn * g[e];
      const double f2 =
          g[ne + e] * g[ne + e] + g[2 * ne + e] * g[2 * ne + e] + g[3 * ne + e] * g[3 * ne + e];
      if (ksa > 0) total += 0.5 * f2 / ksa;
    }
  }
  return total;
}

BondSprings FlatJointLaw::Springs(std::size_t k) const {
  // Every joint acts as long as it exists (its unbonded elements press and rub).
  const double r = radius_[k], area = std::numbers::pi * r * r, r4 = area * r * r;
  return {kn_[k] * area, ks_[k] * area, kn_[k] * e_.BendingFraction() / 4 * r4,
          ks_[k] * e_.TwistFraction() / 2 * r4};
}

double FlatJointLaw::Stiffest() const {
  double stiffest = 0.0;
  for (std::size_t k = 0; k < count_; ++k) {
    stiffest = std::max(stiffest, std::max(double(kn_[k]), double(ks_[k])) * std::numbers::pi *
                                      double(radius_[k]) * radius_[k]);
  }
  return stiffest;
}

std::size_t FlatJointLaw::element_breaks(BreakMode mode) const {
  std::size_t n = 0;
  const auto& bits = mode == BreakMode::kTension ? tensile_breaks_ : shear_breaks_;
  for (std::size_t k = 0; k < count_; ++k) n += static_cast<std::size_t>(std::popcount(bits[k]));
  return n;
}

std::size_t FlatJointLaw::MemoryBytes() const {
  const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(i_) + bytes(j_) + bytes(state_) + bytes(out_) + bytes(kn_) + bytes(ks_) +
         bytes(sigma_c_) + bytes(cohesion_) + bytes(radius_) + bytes(break_stress_) + bytes(tx_) +
         bytes(ty_) + bytes(tz_) + bytes(bonded_) + bytes(installed_) + bytes(tensile_breaks_) +
         bytes(shear_breaks_) + bytes(elem_);
}

}  // namespace rocklab::dem
