#include "dem/parallel_bond.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace rocklab::dem {

Bond Bond::Make(std::uint32_t i, std::uint32_t j, double ri, double rj, const BondProperties& p) {
  Bond b;
  b.i = i;
  b.j = j;
  b.kn = static_cast<float>(p.normal_stiffness);
  b.ks = static_cast<float>(p.shear_stiffness);
  b.sigma_c = static_cast<float>(p.tensile_strength);
  b.tau_c = static_cast<float>(p.shear_strength);
  b.radius = static_cast<float>(p.radius_multiplier * std::min(ri, rj));
  return b;
}

BondStore::BondStore(const std::vector<Bond>& bonds, const std::vector<double>& mass) : count(bonds.size()) {
  static_assert(std::has_single_bit(kLanes));
  lane_bits = static_cast<std::size_t>(std::countr_zero(kLanes));
  lane_mask = kLanes - 1;
  const std::size_t n = count == 0 ? 0 : (count + kLanes - 1) / kLanes * kLanes;
  for (auto* a : {&i, &j}) a->reserve(n);
  for (auto* a : {&kn, &ks, &sigma_c, &tau_c, &radius, &root_mass}) a->reserve(n);
  state.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Bond& b = bonds[std::min(k, count - 1)];
    i.push_back(b.i);
    j.push_back(b.j);
    kn.push_back(b.kn);
    ks.push_back(b.ks);
    sigma_c.push_back(b.sigma_c);
    tau_c.push_back(b.tau_c);
    radius.push_back(b.radius);
    root_mass.push_back(static_cast<float>(std::sqrt(mass[b.i] * mass[b.j] / (mass[b.i] + mass[b.j]))));
    std::uint8_t st = static_cast<std::uint8_t>(b.broken) | (b.touching ? kTouching : 0);
    if (k >= count) st = static_cast<std::uint8_t>(BreakMode::kTension) | kReported | kPad;
    state.push_back(st);
  }
  for (auto* a : {&fx, &fy, &fz, &cx, &cy, &cz, &sx, &sy, &sz}) a->assign(n, 0.0);
  for (std::size_t k = 0; k < count; ++k) {
    const Bond& b = bonds[k];
    fx[k] = b.force.x, fy[k] = b.force.y, fz[k] = b.force.z;
    cx[k] = b.couple.x, cy[k] = b.couple.y, cz[k] = b.couple.z;
    sx[k] = b.shear.x, sy[k] = b.shear.y, sz[k] = b.shear.z;
  }
  out.assign(6 * n, 0.0f);
}

Bond BondStore::Get(std::size_t k) const {
  Bond b;
  b.i = i[k];
  b.j = j[k];
  b.kn = kn[k];
  b.ks = ks[k];
  b.sigma_c = sigma_c[k];
  b.tau_c = tau_c[k];
  b.radius = radius[k];
  b.broken = Mode(k);
  b.touching = (state[k] & kTouching) != 0;
  b.force = {fx[k], fy[k], fz[k]};
  b.couple = {cx[k], cy[k], cz[k]};
  b.shear = {sx[k], sy[k], sz[k]};
  b.load = Load(k);
  return b;
}

void BondStore::Retire(std::size_t k) {
  fx[k] = fy[k] = fz[k] = 0.0;
  cx[k] = cy[k] = cz[k] = 0.0;
  state[k] |= kReported;
}

std::size_t BondStore::MemoryBytes() const {
  const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t total = bytes(i) + bytes(j) + bytes(state);
  for (const auto* a : {&kn, &ks, &sigma_c, &tau_c, &radius, &root_mass, &out}) total += bytes(*a);
  for (const auto* a : {&fx, &fy, &fz, &cx, &cy, &cz, &sx, &sy, &sz}) total += bytes(*a);
  return total;
}

}  // namespace rocklab::dem
