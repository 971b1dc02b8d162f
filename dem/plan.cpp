#include "dem/plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/machine.hpp"
#include "dem/contact.hpp"
#include "dem/scene.hpp"

namespace rocklab::dem {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kBondStepsPerSecond = 35e6;     // one core, docs/benchmarks.md
constexpr double kElementStepsPerSecond = 37e6;  // one core, flat-joint elements
// Memory while the 500k disc steps (heaptrack, docs/benchmarks.md): a sphere's arrays 156 B and
// its share of the neighbour list 77 B; a parallel bond's store 141 B and the engine's incidence
// 6 B; the executable's own pages 22 MB.
constexpr double kBytesPerSphere = 240.0;
constexpr double kBytesPerBond = 147.0;
constexpr double kProcessBytes = 22e6;
constexpr double kBytesPerRow = 160.0;          // a history row with its energies
constexpr double kPackSecondsPerSphere = 1e-4;  // random packing: 0.07-0.13 ms a sphere, 5k-500k
constexpr double kMinCrossings = 10.0;   // a loading shorter than this is an impact, not a test
constexpr double kMinShpbSteps = 100.0;  // steps of the pulse
constexpr double kMinSamples = 20.0;     // uct: the modulus and Poisson fit's samples
constexpr double kWaveSpeedMin = 1.0, kWaveSpeedMax = 1e6;  // m/s: beyond, no material

// A bond's bytes under the scene's law (a flat joint: 97 + 32 a element, dem/bond/flat_joint.hpp).
double BytesPerBond(const SceneConfig& c) {
  if (c.bond.model != "flat_joint") return kBytesPerBond;
  return 97.0 + 32.0 * c.flat_joint.radial_elements * c.flat_joint.angular_elements;
}

// A bond-step's time under the scene's law over a parallel bond's: a flat joint's elements run
// at 37 M element-steps a second on one core (bench/dem_bench FlatJointDiscSteps).
double BondStepCost(const SceneConfig& c) {
  if (c.bond.model != "flat_joint") return 1.0;
  return kBondStepsPerSecond / kElementStepsPerSecond * c.flat_joint.radial_elements *
         c.flat_joint.angular_elements;
}

double Gauge(const SceneConfig& c) { return c.Disc() ? c.specimen.diameter : c.specimen.length; }

// One layer of spheres: a random disc no thicker than its largest sphere; an hcp disc too thin
// for a second lattice layer (layers 2 sqrt(2/3) r apart, the centres a radius inside the faces).
bool OneLayer(const SceneConfig& c, double rmax) {
  if (!c.Disc()) return false;
  const double r = c.specimen.particle_radius;
  if (c.specimen.packing == Packing::kHcp)
    return c.specimen.thickness - 2 * r < 2 * std::sqrt(2.0 / 3.0) * r;
  return c.specimen.thickness <= 2 * rmax * (1 + 1e-9);
}

double BondsPerSphere(const SceneConfig& c, bool one_layer) {
  const bool hcp = c.specimen.packing == Packing::kHcp;
  if (hcp) return one_layer ? 3.0 : 5.7;  // measured on the hcp packings
  // Packed to a contact number (the scenes' default: 5, one layer 3.5), or to a porosity, where a
  // 3-D packing's pairs within the bonds' reach number some 6 a sphere at interlocking 0.5 (4.49
  // bonds a sphere on the 6.6k disc, 4.9 at 500k).
  const SpecimenOptions& s = c.specimen;
  const bool to_porosity = s.contact_number <= 0 && s.porosity > 0;
  const double z = s.contact_number > 0 ? s.contact_number
                   : one_layer          ? 3.5
                   : to_porosity        ? 6.0
                                        : 5.0;
  return 0.5 * z * (1 + c.bond.interlocking_range);
}

// The critical step's springs over the mean bonds a sphere, as one sphere's sqrt(m / k) takes
// them: what the engine's bound (Gershgorin's on the 6 x 6 blocks, dem/sphere_stiffness.hpp)
// reads on the smallest spheres, fitted to the specimens of tests/dem/plan_test.cpp (hcp 1.42 x
// the single sphere's step with all its bonds, random packings 1.48-1.65 x).
double StepSprings(const SceneConfig& c, double per_sphere) {
  return per_sphere * (c.specimen.packing == Packing::kHcp ? 1.54 : 1.46);
}

double SphereCount(const SceneConfig& c, double r, bool one_layer) {
  const SpecimenOptions& s = c.specimen;
  const bool hcp = s.packing == Packing::kHcp;
  const double face = 0.25 * kPi * s.diameter * s.diameter;
  // A lattice's centres lie a radius inside the rim: its face less that ring.
  const double inner = 0.25 * kPi * (s.diameter - 2 * r) * (s.diameter - 2 * r);
  if (one_layer) return hcp ? inner * 0.9069 / (kPi * r * r) : face * 0.81 / (kPi * r * r);
  const double solid = hcp ? 0.74 : 1.0 - (s.porosity > 0 ? s.porosity : 0.4);
  return face * (c.Disc() ? s.thickness : s.length) * solid / (4.0 / 3.0 * kPi * r * r * r);
}

// A pair's springs: the bond's (over its area) and the contact's.
double PairStiffness(const SceneConfig& c, double r) {
  const double lambda_r = c.bond.radius_multiplier * r;
  const double bond =
      std::max(c.bond.normal_stiffness, c.bond.shear_stiffness) * kPi * lambda_r * lambda_r;
  const ContactProperties cp = ContactPropertiesOf(c);
  const double contact = WithContactLaw(cp.model, [&]<class Law>(Law) {
    const auto [kn, ks] = Law::StepStiffness(cp, r);
    return std::max(kn, ks);
  });
  return bond + contact;
}

double SphereMass(const SceneConfig& c, double r) {
  return c.specimen.density * 4.0 / 3.0 * kPi * r * r * r;
}

std::string Seconds(double s) {
  if (s >= 86400 * 365) return fmt::format("{:.3g} years", s / (86400 * 365));
  if (s >= 86400) return fmt::format("{:.3g} days", s / 86400);
  if (s >= 3600) return fmt::format("{:.3g} h", s / 3600);
  return fmt::format("{:.3g} s", s);
}

std::string LoadingKey(const SceneConfig& c) {
  return c.loading.platen_velocity > 0
             ? fmt::format("loading.platen_velocity = {:.4g} m/s", c.loading.platen_velocity)
             : fmt::format("loading.strain_rate = {:.4g} /s", c.loading.strain_rate);
}

[[noreturn]] void Refuse(std::string key, std::string what, std::string expected) {
  throw core::InputError(
      core::Error{core::Location{{}, 0, 0, std::move(key)}, std::move(what), std::move(expected)});
}

// The key whose value makes the sphere count: the radius, or a dimension far out of proportion.
std::string CountKey(const SceneConfig& c) {
  const SpecimenOptions& s = c.specimen;
  const double other = c.Disc() ? s.thickness : s.length;
  if (other > 20 * s.diameter) return c.Disc() ? "specimen.thickness" : "specimen.length";
  if (s.diameter > 20 * other && !c.Disc()) return "specimen.diameter";
  return "specimen.particle_radius";
}

// The key that makes the step count: the loading's length, the safety factor, or the step.
std::string StepKey(const SceneConfig& c, const ScenePlan& plan) {
  if (c.scene.kind != SceneKind::kShpb && plan.loading_time > 1.0)
    return c.loading.platen_velocity > 0 ? "loading.platen_velocity" : "loading.strain_rate";
  if (c.time.safety_factor < 0.05) return "time.safety_factor";
  return "specimen.particle_radius";
}

std::string StepCause(const SceneConfig& c, const ScenePlan& plan) {
  return fmt::format(
      "the loading lasts {} ({}{}) and the time step is {:.3g} s (time.safety_factor = {:.3g} of "
      "sqrt(m / k) "
      "for spheres of {:.3g} m, specimen.density = {:.4g} kg/m^3)",
      Seconds(plan.loading_time),
      c.scene.kind == SceneKind::kShpb ? "the striker's pulse" : LoadingKey(c),
      c.scene.kind == SceneKind::kShpb
          ? ""
          : fmt::format(", loading.max_strain = {:.3g}", c.loading.max_strain),
      plan.time_step, c.time.safety_factor, c.specimen.particle_radius, c.specimen.density);
}

}  // namespace

std::string ScenePlan::Describe() const {
  return fmt::format("about {:.3g} spheres, {:.3g} bonds, {:.3g} steps of {:.3g} s, {}, {} of CPU",
                     spheres, bonds, steps, time_step, core::ByteText(bytes), Seconds(cpu_seconds));
}

ScenePlan PlanScene(const SceneConfig& c) {
  ScenePlan plan;
  const double r = c.specimen.particle_radius;
  // An hcp lattice's spheres are all of the mean radius; a random packing's range over the ratio.
  const double ratio =
      c.specimen.packing == Packing::kHcp ? 1.0 : std::max(1.0, c.specimen.size_ratio);
  const double rmin = 2 * r / (1 + ratio);
  const bool one_layer = OneLayer(c, ratio * rmin);
  const double per_sphere = BondsPerSphere(c, one_layer);
  plan.spheres = SphereCount(c, r, one_layer);
  plan.bonds = plan.spheres * per_sphere;
  // The critical step of the smallest sphere with all its springs, as the engine takes it.
  const double pairs = std::max(1.0, StepSprings(c, per_sphere));
  plan.time_step =
      c.time.safety_factor * std::sqrt(SphereMass(c, rmin) / (pairs * PairStiffness(c, rmin)));
  plan.crossing_time = Gauge(c) / (2 * r) * std::sqrt(SphereMass(c, r) / PairStiffness(c, r));
  const bool shpb = c.scene.kind == SceneKind::kShpb;
  if (shpb) {
    plan.loading_time = 1.25 * c.striker.PulseDuration(c.bars.WaveSpeed());
  } else {
    const double velocity = c.loading.platen_velocity > 0 ? c.loading.platen_velocity
                                                          : c.loading.strain_rate * Gauge(c);
    plan.loading_time = c.loading.max_strain * Gauge(c) / velocity;
    plan.strain_per_crossing = velocity * plan.crossing_time / Gauge(c);
    plan.quasi_static = plan.strain_per_crossing <= kMaxStrainPerCrossing;
  }
  plan.steps = std::ceil(plan.loading_time / plan.time_step);
  const double rows = plan.steps / std::max(1, c.output.history_every);
  const double samples = c.Disc() ? 0.0 : plan.steps / std::max(1, c.measure.every);
  plan.bytes = kProcessBytes + plan.spheres * kBytesPerSphere + plan.bonds * BytesPerBond(c) +
               rows * kBytesPerRow + samples * 24.0;
  plan.cpu_seconds =
      plan.steps * (plan.bonds * BondStepCost(c) + plan.spheres) / kBondStepsPerSecond +
      (c.specimen.packing == Packing::kHcp ? 0.0 : plan.spheres * kPackSecondsPerSphere);
  return plan;
}

void CheckLoading(const SceneConfig& c, const ScenePlan& plan) {
  const double speed = Gauge(c) / plan.crossing_time;
  if (!(speed >= kWaveSpeedMin && speed <= kWaveSpeedMax)) {
    const bool density = c.specimen.density < 100 || c.specimen.density > 1e5;
    const double r = c.specimen.particle_radius * c.bond.radius_multiplier;
    const bool contact =
        c.contact.normal_stiffness > c.bond.normal_stiffness * std::numbers::pi * r * r;
    Refuse(
        density   ? "specimen.density"
        : contact ? "contact.normal_stiffness"
                  : "bond.normal_stiffness",
        fmt::format("a stress wave would run through these spheres at {:.3g} m/s (specimen.density "
                    "= {:.4g} kg/m^3, "
                    "contact.normal_stiffness = {:.4g} N/m, bond.normal_stiffness = {:.4g} Pa/m): "
                    "no material does",
                    speed, c.specimen.density, c.contact.normal_stiffness, c.bond.normal_stiffness),
        "a density and stiffnesses of a rock (its P-wave speed is 1,000-7,000 m/s)");
  }
  if (c.scene.kind == SceneKind::kShpb) {
    if (plan.steps < kMinShpbSteps) {
      Refuse("striker.length",
             fmt::format("the striker's pulse lasts {:.3g} s, {:.3g} time steps of {:.3g} s",
                         plan.loading_time, plan.steps, plan.time_step),
             fmt::format("a pulse of at least {:.0f} steps", kMinShpbSteps));
    }
    return;
  }
  const std::string key =
      c.loading.platen_velocity > 0 ? "loading.platen_velocity" : "loading.strain_rate";
  if (plan.loading_time < kMinCrossings * plan.crossing_time) {
    Refuse(
        key,
        fmt::format("{}: the platens reach loading.max_strain = {:.3g} in {:.3g} s, {:.3g} times "
                    "the {:.3g} s a stress wave takes "
                    "to cross the specimen: an impact, not a quasi-static test",
                    LoadingKey(c), c.loading.max_strain, plan.loading_time,
                    plan.loading_time / plan.crossing_time, plan.crossing_time),
        fmt::format("a platen speed of at most {:.3g} m/s (quasi-static: {:.0e} strain a wave "
                    "crossing); a dynamic test between "
                    "virtual bars is scene.kind = \"shpb\"",
                    kMaxStrainPerCrossing * Gauge(c) / plan.crossing_time, kMaxStrainPerCrossing));
  }
  if (plan.steps < 2.0 * c.output.history_every) {
    Refuse("output.history_every",
           fmt::format("the loading ends in {:.3g} steps, output.history_every = {}", plan.steps,
                       c.output.history_every),
           "a history row at least every half of the run");
  }
  if (!c.Disc() && plan.steps < kMinSamples * c.measure.every) {
    Refuse("measure.every",
           fmt::format("the loading ends in {:.3g} steps: {:.3g} samples at measure.every = {}",
                       plan.steps, plan.steps / c.measure.every, c.measure.every),
           fmt::format("at least {:.0f} samples for the modulus and Poisson's ratio", kMinSamples));
  }
}

void CheckCost(const SceneConfig& c, const ScenePlan& plan, const CostLimits& limits) {
  if (!limits.allow_long && !(plan.steps <= limits.max_steps)) {
    Refuse(StepKey(c, plan),
           fmt::format("the run would take {:.3g} steps: {}", plan.steps, StepCause(c, plan)),
           fmt::format("at most {:.0e} steps, or --allow-long to run it anyway", limits.max_steps));
  }
  const double memory = limits.max_bytes > 0 ? limits.max_bytes : 0.8 * core::PhysicalMemoryBytes();
  if (!(plan.bytes <= memory)) {
    const double specimen = plan.spheres * kBytesPerSphere + plan.bonds * BytesPerBond(c);
    const bool history = specimen < 0.5 * plan.bytes;
    Refuse(history ? "output.history_every" : CountKey(c),
           fmt::format("the run needs about {}, more than the {} this machine can give: {:.3g} "
                       "spheres of specimen.particle_radius = "
                       "{:.3g} m in a specimen of {:.3g} x {:.3g} m take {}, {:.3g} history rows "
                       "(output.history_every = {}) {}",
                       core::ByteText(plan.bytes), core::ByteText(memory), plan.spheres,
                       c.specimen.particle_radius, c.specimen.diameter,
                       c.Disc() ? c.specimen.thickness : c.specimen.length,
                       core::ByteText(specimen), plan.steps / std::max(1, c.output.history_every),
                       c.output.history_every, core::ByteText(plan.bytes - specimen)),
           history
               ? "fewer history rows (a larger output.history_every) or fewer steps"
               : "a specimen of fewer spheres (a larger particle_radius or a smaller specimen)");
  }
  if (!limits.allow_long && !(plan.cpu_seconds <= limits.max_cpu_seconds)) {
    const std::string key = plan.spheres > 1e6 ? CountKey(c) : StepKey(c, plan);
    Refuse(key,
           fmt::format("the run would take about {} of CPU ({:.3g} spheres, {:.3g} steps)",
                       Seconds(plan.cpu_seconds), plan.spheres, plan.steps),
           fmt::format("at most {} of CPU, or --allow-long to run it anyway",
                       Seconds(limits.max_cpu_seconds)));
  }
}

ScenePlan CheckedPlan(const SceneConfig& c, const CostLimits& limits, int runs) {
  ScenePlan plan = PlanScene(c);
  CheckLoading(c, plan);
  plan.cpu_seconds *= runs;
  CheckCost(c, plan, limits);
  return plan;
}

}  // namespace rocklab::dem
