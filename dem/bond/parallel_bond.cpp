#include "dem/bond/parallel_bond.hpp"

#include <algorithm>
#include <cmath>

namespace rocklab::dem {

BondStore::BondStore(std::vector<Bond>&& bonds, const std::vector<double>& mass)
    : count(bonds.size()) {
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
    root_mass.push_back(
        static_cast<float>(std::sqrt(mass[b.i] * mass[b.j] / (mass[b.i] + mass[b.j]))));
    std::uint8_t st = static_cast<std::uint8_t>(b.broken) | (b.touching ? kTouching : 0);
    if (k >= count) st = static_cast<std::uint8_t>(BreakMode::kTension) | kReported | kPad;
    state.push_back(st);
  }
  std::vector<Bond>().swap(bonds);
  // An installed bond carries nothing yet.
  for (auto* a : {&fx, &fy, &fz, &cx, &cy, &cz, &sx, &sy, &sz}) a->assign(n, 0.0);
  out.assign(kOutParts * n, 0.0f);
}

BondRecord BondStore::Get(std::size_t k) const {
  BondRecord b;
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

void ParallelBondLaw::Advance(const BondStep& step, std::size_t first, std::size_t last,
                              BondWork& work) {
  PairWorkT<Lanes> lanes;
  int broke = 0;
  WithContactLaw(step.contact.model, [&]<class Law>(Law) {
    for (std::size_t blk = first; blk < last; ++blk) {
      const std::size_t q = blk * kLanes;
      if (q + kPrefetchBonds < s_.padded()) s_.Prefetch(q + kPrefetchBonds);
      broke += UpdateBondBlock<Law>(s_, q, step, lanes);
    }
  });
  work.strain += Sum(lanes.strain);
  work.friction += Sum(lanes.friction);
  work.damping += Sum(lanes.damping);
  work.broke += static_cast<std::size_t>(broke);
}

BrokenBond ParallelBondLaw::Break(std::size_t k, const Vec3& n) const {
  const BondRecord b = s_.Get(k);
  return {b.broken == BreakMode::kTension ? b.TensileStress(n) : b.ShearStress(n), b.Energy(n)};
}

double ParallelBondLaw::Energy(const Vec3* x) const {
  const auto blocks = static_cast<std::ptrdiff_t>(s_.padded() / kLanes);
  double e = 0.0;
#pragma omp parallel for if (s_.count > 4096) schedule(static) reduction(+ : e)
  for (std::ptrdiff_t blk = 0; blk < blocks; ++blk) {
    const std::size_t q = static_cast<std::size_t>(blk) * kLanes;
    if (q + kPrefetchBonds < s_.padded()) s_.Prefetch(q + kPrefetchBonds);
    using Bits = stdx::rebind_simd_t<std::int32_t, Lanes>;
    const Bits bits = stdx::static_simd_cast<Bits>(
        stdx::rebind_simd_t<std::uint8_t, Lanes>(&s_.state[q], stdx::element_aligned));
    const LaneMask intact = stdx::static_simd_cast<Lanes>(bits & BondStore::kModeBits) == 0;
    if (stdx::none_of(intact)) continue;
    const Vec3T<Lanes> d = GatherLanes(x, &s_.j[q]) - GatherLanes(x, &s_.i[q]);
    const auto at = [q](const std::vector<double>& a) {
      return Lanes(&a[q], stdx::element_aligned);
    };
    const Vec3T<Lanes> force{at(s_.fx), at(s_.fy), at(s_.fz)},
        couple{at(s_.cx), at(s_.cy), at(s_.cz)};
    const Lanes held =
        BondStrainEnergy<Lanes>(force, couple, LoadLanes(&s_.kn[q]), LoadLanes(&s_.ks[q]),
                                LoadLanes(&s_.radius[q]), (1.0 / Sqrt(Dot(d, d))) * d);
    e += Sum(Select(intact, held, Lanes(0)));
  }
  return e;
}

BondSprings ParallelBondLaw::Springs(std::size_t k) const {
  if (s_.Mode(k) != BreakMode::kNone) return {};
  const Bond b = s_.Get(k);
  return {b.kn * b.Area(), b.ks * b.Area(), b.kn * b.Inertia(), b.ks * b.Polar()};
}

double ParallelBondLaw::Stiffest() const {
  double stiffest = 0.0;
  for (std::size_t b = 0; b < s_.count; ++b) {
    const double area = std::numbers::pi * double(s_.radius[b]) * s_.radius[b];
    stiffest = std::max(stiffest, std::max(double(s_.kn[b]), double(s_.ks[b])) * area);
  }
  return stiffest;
}

}  // namespace rocklab::dem
