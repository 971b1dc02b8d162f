#include "core/rng.hpp"

#include <cmath>

namespace rocklab::core {

namespace {
__extension__ typedef unsigned __int128 Uint128;
}  // namespace

std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Rng::Rng(std::uint64_t seed) : Rng(seed, true) {}

Rng::Rng(std::uint64_t key, bool) : key_(key) {
  std::uint64_t state = key;
  for (auto& word : s_) word = SplitMix64(state);
}

Rng Rng::Stream(std::string_view name, std::uint64_t index) const {
  // Mix the parent key, the name and the index through SplitMix64 outputs so that nearby
  // indices and similar names give unrelated keys.
  std::uint64_t state = key_ ^ HashName(name);
  const std::uint64_t a = SplitMix64(state);
  state = a ^ (index * 0xd1342543de82ef95ULL + 0x632be59bd9b4e019ULL);
  return Rng(SplitMix64(state), true);
}

std::uint64_t Rng::Next() {
  const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return result;
}

double Rng::Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

std::uint64_t Rng::Below(std::uint64_t n) {
  // Lemire, "Fast random integer generation in an interval", ACM TOMACS 2019.
  Uint128 m = static_cast<Uint128>(Next()) * n;
  auto low = static_cast<std::uint64_t>(m);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      m = static_cast<Uint128>(Next()) * n;
      low = static_cast<std::uint64_t>(m);
    }
  }
  return static_cast<std::uint64_t>(m >> 64);
}

double Rng::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_normal_;
  }
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {
    u = 2.0 * Uniform() - 1.0;
    v = 2.0 * Uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_normal_ = v * factor;
  has_spare_ = true;
  return u * factor;
}

double Rng::Weibull(double scale, double shape) {
  // 1 - u lies in (0, 1], so the logarithm is finite.
  const double u = Uniform();
  return scale * std::pow(-std::log1p(-u), 1.0 / shape);
}

}  // namespace rocklab::core
