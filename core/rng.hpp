// The one random-number generator of rocklab, with streams that do not depend on thread count.
//
// Rng is xoshiro256** (Blackman & Vigna, "Scrambled linear pseudorandom number generators",
// ACM TOMS 2021), its 256-bit state filled from a 64-bit key by SplitMix64, as its authors
// recommend. A run's config holds one seed; every consumer derives its own stream from it by
// name and index:
//
//   core::Rng root(config.seed);
//   core::Rng grain_rng = root.Stream("grain", grain_id);       // the same for any thread
//   core::Rng noise = root.Stream("noise").Stream("channel", 1);  // streams nest
//
// A stream depends only on the root seed and the path of (name, index) pairs that led to it,
// never on how many numbers were drawn before or on which thread asks, so the same seed gives
// the same result on any thread count. Distributions are implemented here (not std::), so
// values are the same with every standard library.
#pragma once

#include <cstdint>
#include <limits>
#include <string_view>

namespace rocklab::core {

// SplitMix64 step (Steele, Lea & Flood 2014): advances `state` and returns the next output.
std::uint64_t SplitMix64(std::uint64_t& state);
// 64-bit FNV-1a of a name, for stream tags.
constexpr std::uint64_t HashName(std::string_view name) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

class Rng {
 public:
  using result_type = std::uint64_t;

  explicit Rng(std::uint64_t seed);

  // The child stream (name, index) of this generator's key; independent of draws made so far.
  Rng Stream(std::string_view name, std::uint64_t index = 0) const;

  // UniformRandomBitGenerator interface.
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }
  result_type operator()() { return Next(); }

  std::uint64_t Next();
  // Uniform on [0, 1) with 53 random bits.
  double Uniform();
  // Uniform on [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer on [0, n), without modulo bias (Lemire 2019). n > 0.
  std::uint64_t Below(std::uint64_t n);
  // Standard normal by the Marsaglia polar method.
  double Normal();
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }
  // Weibull with scale eta0 > 0 and shape m > 0 by inverse transform:
  // eta = eta0 (-ln(1 - u))^(1/m), the inverse of F(eta) = 1 - exp(-(eta/eta0)^m).
  double Weibull(double scale, double shape);

  std::uint64_t key() const { return key_; }

 private:
  Rng(std::uint64_t key, bool);
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t key_;
  std::uint64_t s_[4];
  double spare_normal_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace rocklab::core
