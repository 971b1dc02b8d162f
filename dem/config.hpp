// The `rocklab dem run` scene file (keys as in docs/dem.md, generated from these schemas).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/config.hpp"

namespace rocklab::dem {

enum class SceneKind { kBdt, kUct };

struct SceneOptions {
  SceneKind kind = SceneKind::kBdt;  // bdt: disc loaded across a diameter; uct: cylinder along its axis
  static void Describe(core::Schema<SceneOptions>& s);
};

struct SpecimenOptions {
  double diameter = 0.0;          // m
  double thickness = 0.0;         // m, bdt (2 radius: one particle layer)
  double length = 0.0;            // m, uct
  double particle_radius = 0.0;   // m
  double density = 2650.0;        // kg/m^3
  std::string packing = "hcp";
  std::uint64_t seed = 1;
  static void Describe(core::Schema<SpecimenOptions>& s);
};

struct ContactOptions {
  double normal_stiffness = 0.0;  // N/m
  double stiffness_ratio = 2.5;   // kn / ks
  double friction = 0.5;
  double damping = 0.7;           // local (non-viscous) damping alpha
  double viscous_damping = 0.0;   // dashpot, fraction of critical
  static void Describe(core::Schema<ContactOptions>& s);
};

struct BondOptions {
  double normal_stiffness = 0.0;   // Pa/m
  double shear_stiffness = 0.0;    // Pa/m
  double tensile_strength = 0.0;   // Pa
  double shear_strength = 0.0;     // Pa
  double radius_multiplier = 1.0;
  double interlocking_range = 0.01;  // gap / smaller radius at which pairs are bonded
  static void Describe(core::Schema<BondOptions>& s);
};

struct LoadingOptions {
  double platen_velocity = 0.0;   // m/s, closing speed of the two platens
  double platen_friction = 0.5;
  double stop_fraction = 0.5;     // stop once the load has fallen to this fraction of its peak
  double max_strain = 0.05;       // stop at this platen strain whatever happens
  static void Describe(core::Schema<LoadingOptions>& s);
};

struct TimeOptions {
  double safety_factor = 0.5;     // of the critical time step
  static void Describe(core::Schema<TimeOptions>& s);
};

struct OutputOptions {
  int history_every = 50;         // steps between history rows
  static void Describe(core::Schema<OutputOptions>& s);
};

struct SceneConfig {
  SceneOptions scene;
  SpecimenOptions specimen;
  ContactOptions contact;
  BondOptions bond;
  LoadingOptions loading;
  TimeOptions time;
  OutputOptions output;
  static void Describe(core::Schema<SceneConfig>& s);
  void Validate(core::TableChecker& check) const;
};

}  // namespace rocklab::dem

template <>
struct rocklab::core::EnumNames<rocklab::dem::SceneKind> {
  static constexpr std::array<std::pair<rocklab::dem::SceneKind, std::string_view>, 2> kValues{
      {{rocklab::dem::SceneKind::kBdt, "bdt"}, {rocklab::dem::SceneKind::kUct, "uct"}}};
};
