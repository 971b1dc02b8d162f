// The DEM's speed/accuracy trade: a one-layer random Brazilian disc (D = 20 mm, size ratio 1.5,
// curved jaws of 2 alpha = 20 degrees) run with one knob moved at a time from the reference
// (30 particles per diameter, time step 0.5 of the critical, closing at a strain rate of 5 /s,
// local damping 0.7), three seeds each: the peak and crack-damage stresses, where the first
// macro crack began (|y| / R of its first break: 0 at the centre, 1 under a jaw), and the CPU
// time. The bond stiffness per area scales as E / (2 r) with the mean radius r, so that the
// disc's modulus stays put across resolutions; the contact stiffness is kn_bond pi r^2.
// A last block sets the one-layer disc against a 3-D one (thickness 5 mean diameters).
// Run by scripts/bench.sh into docs/bench/dem_trade.txt; `dem_trade quick` runs one seed.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "dem/scene.hpp"

namespace {

using namespace rocklab::dem;

constexpr double kDiameter = 20e-3, kModulus = 15e9;

struct Setting {
  double per_diameter = 30, safety = 0.5, strain_rate = 5, damping = 0.7;
  double thickness_diameters = 0;  // 0: one layer
};

SceneConfig Scene(const Setting& s, std::uint64_t seed) {
  SceneConfig c;
  c.scene.kind = SceneKind::kBdt;
  const double r = kDiameter / (2 * s.per_diameter);
  c.specimen.diameter = kDiameter;
  c.specimen.particle_radius = r;
  c.specimen.size_ratio = 1.5;
  c.specimen.packing = rocklab::dem::Packing::kRandom;
  c.specimen.seed = seed;
  const double rmax = 2 * r * 1.5 / 2.5;
  c.specimen.thickness = s.thickness_diameters > 0 ? s.thickness_diameters * 2 * r : 2 * rmax;
  const double kn = kModulus / (2 * r);
  c.bond = {kn, kn / 2.5, 10e6, 20e6, 1.0, 0.01};
  c.contact.normal_stiffness = kn * 3.141592653589793 * r * r;
  c.contact.damping = s.damping;
  c.loading.strain_rate = s.strain_rate;
  c.loading.jaws = Jaws::kCurved;
  c.loading.stop_fraction = 0.7;
  c.loading.max_strain = 0.02;
  c.time.safety_factor = s.safety;
  c.output.history_every = 1000000;
  return c;
}

struct Stats {
  double mean = 0, sd = 0;
};

Stats Of(const std::vector<double>& v) {
  Stats s;
  if (v.empty()) return s;
  for (const double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  for (const double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(s.sd / static_cast<double>(v.size() - 1)) : 0.0;
  return s;
}

void Row(const std::string& knob, const std::string& value, const Setting& s, int seeds) {
  std::vector<double> peak, damage, origin, seconds, particles, steps;
  for (int seed = 1; seed <= seeds; ++seed) {
    rocklab::core::NullProgress progress;
    const auto t0 = std::chrono::steady_clock::now();
    const SceneResult r = RunScene(Scene(s, static_cast<std::uint64_t>(seed)), progress);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    peak.push_back(r.peak_stress * 1e-6);
    if (r.crack_damage_stress) damage.push_back(*r.crack_damage_stress * 1e-6);
    if (r.crack_origin) origin.push_back(std::abs(r.crack_origin->y) / (0.5 * kDiameter));
    particles.push_back(static_cast<double>(r.particles));
    steps.push_back(static_cast<double>(r.steps));
  }
  const Stats p = Of(peak), d = Of(damage), o = Of(origin), t = Of(seconds);
  const auto shown = [](const std::vector<double>& v, const Stats& st, bool spread) {
    if (v.empty()) return std::string("-");
    return spread ? fmt::format("{:.2f} +- {:.2f}", st.mean, st.sd)
                  : fmt::format("{:.2f}", st.mean);
  };
  fmt::print("| {} | {} | {:.0f} | {:.0f} | {} | {} ({}/{}) | {} | {:.1f} |\n", knob, value,
             Of(particles).mean, Of(steps).mean, shown(peak, p, true), shown(damage, d, true),
             damage.size(), seeds, shown(origin, o, false), t.mean);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 && std::strcmp(argv[1], "quick") == 0 ? 1 : 3;
  fmt::print(
      "| knob | value | particles | steps | peak (MPa) | crack damage (MPa) (runs with a macro "
      "crack) | crack start abs(y)/R | CPU s per run |\n");
  fmt::print("|---|---|---|---|---|---|---|---|\n");
  // One knob at a time from the reference.
  const auto sweep = [seeds](const char* knob, std::initializer_list<double> values,
                             double Setting::*field) {
    for (const double v : values) {
      Setting s;
      s.*field = v;
      Row(knob, fmt::format("{}", v), s, seeds);
    }
  };
  sweep("particles per diameter", {15, 20, 30, 45, 60}, &Setting::per_diameter);
  sweep("time step / critical", {0.1, 0.25, 0.5, 0.9}, &Setting::safety);
  sweep("strain rate (1/s)", {1, 2, 5, 20, 50}, &Setting::strain_rate);
  sweep("local damping", {0.3, 0.5, 0.7, 0.9}, &Setting::damping);
  Row("disc", "one layer", Setting{}, seeds);
  Setting thick;
  thick.thickness_diameters = 5;
  Row("disc", "3-D, 5 diameters thick", thick, seeds);
  return 0;
}
