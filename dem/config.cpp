#include "dem/config.hpp"

#include <fmt/format.h>

#include "dem/bond/flat_joint.hpp"
#include "dem/contact.hpp"

namespace rocklab::dem {

void SceneOptions::Describe(core::Schema<SceneOptions>& s) {
  s.Field("kind", &SceneOptions::kind,
          "bdt: disc between platens across a diameter; uct: cylinder along its axis; shpb: the "
          "specimen between Hopkinson bars");
  s.Field("specimen", &SceneOptions::specimen,
          "shpb: a disc loaded across its diameter, or a cylinder along its axis");
}

void SpecimenOptions::Describe(core::Schema<SpecimenOptions>& s) {
  s.Field("diameter", &SpecimenOptions::diameter, "specimen diameter")
      .Unit("m")
      .Required()
      .Above(0);
  s.Field("thickness", &SpecimenOptions::thickness,
          "disc thickness (bdt); 2 particle_radius: one layer")
      .Unit("m")
      .Min(0);
  s.Field("length", &SpecimenOptions::length, "cylinder length (uct)").Unit("m").Min(0);
  s.Field("particle_radius", &SpecimenOptions::particle_radius, "sphere radius")
      .Unit("m")
      .Required()
      .Above(0);
  s.Field("density", &SpecimenOptions::density, "particle density").Unit("kg/m^3").Above(0);
  s.Field("packing", &SpecimenOptions::packing,
          "hcp: equal spheres on a lattice; random: radius expansion");
  s.Field("size_ratio", &SpecimenOptions::size_ratio,
          "random: largest over smallest radius (uniform between)")
      .Min(1);
  s.Field("porosity", &SpecimenOptions::porosity,
          "random: target porosity (one layer: by area); 0: by contact_number")
      .Min(0)
      .Below(1);
  s.Field("contact_number", &SpecimenOptions::contact_number,
          "random: target contacts per sphere; 0: 3.5 one layer, 5 in 3-D")
      .Min(0);
  s.Field("seed", &SpecimenOptions::seed, "random seed");
  s.Field("packing_cache", &SpecimenOptions::packing_cache,
          "random: a folder that keeps each packing (by its geometry, sizes, porosity, density and "
          "seed) for the next run or process; within a process packings are always reused");
}

void ContactOptions::Describe(core::Schema<ContactOptions>& s) {
  s.Field("model", &ContactOptions::model,
          "the contact law: linear (springs of set stiffness) or hertz_mindlin (elastic spheres)")
      .OneOf(ContactLawNames());
  s.Field("normal_stiffness", &ContactOptions::normal_stiffness,
          "linear: contact normal stiffness (required)")
      .Unit("N/m")
      .Min(0);
  s.Field("stiffness_ratio", &ContactOptions::stiffness_ratio,
          "linear: normal over shear stiffness")
      .Above(0);
  s.Field("youngs_modulus", &ContactOptions::youngs_modulus,
          "hertz_mindlin: Young's modulus of the grains (required)")
      .Unit("Pa")
      .Min(0);
  s.Field("poisson_ratio", &ContactOptions::poisson_ratio,
          "hertz_mindlin: Poisson's ratio of the grains")
      .Min(0)
      .Below(0.5);
  s.Field("restitution", &ContactOptions::restitution,
          "hertz_mindlin: normal coefficient of restitution (1: elastic)")
      .Above(0)
      .Max(1);
  s.Field("friction", &ContactOptions::friction, "contact friction coefficient").Min(0);
  s.Field("damping", &ContactOptions::damping, "local non-viscous damping alpha").Min(0).Below(1);
  s.Field("viscous_damping", &ContactOptions::viscous_damping,
          "linear: contact dashpots, fraction of critical")
      .Min(0)
      .Max(1);
}

void BondOptions::Describe(core::Schema<BondOptions>& s) {
  std::vector<std::string> laws;
  for (const BondLawEntry& law : BondLaws()) laws.emplace_back(law.name);
  s.Field("model", &BondOptions::model,
          "the bond law: parallel (a cement cylinder) or flat_joint (a faceted interface, "
          "[flat_joint])")
      .OneOf(laws);
  s.Field("normal_stiffness", &BondOptions::normal_stiffness, "bond normal stiffness per area")
      .Unit("Pa/m")
      .Required()
      .Min(0);
  s.Field("shear_stiffness", &BondOptions::shear_stiffness, "bond shear stiffness per area")
      .Unit("Pa/m")
      .Required()
      .Min(0);
  s.Field("tensile_strength", &BondOptions::tensile_strength, "bond tensile strength sigma_c")
      .Unit("Pa")
      .Required()
      .Min(0);
  s.Field("shear_strength", &BondOptions::shear_strength, "bond shear strength tau_c")
      .Unit("Pa")
      .Required()
      .Min(0);
  s.Field("radius_multiplier", &BondOptions::radius_multiplier,
          "bond radius over the smaller particle radius")
      .Above(0);
  s.Field("interlocking_range", &BondOptions::interlocking_range,
          "largest gap bonded, over the smaller radius")
      .Min(0);
}

void FlatJointOptions::Describe(core::Schema<FlatJointOptions>& s) {
  s.Field("radial_elements", &FlatJointOptions::radial_elements,
          "rings the joint's disc is cut into")
      .Min(1)
      .Max(8);
  s.Field("angular_elements", &FlatJointOptions::angular_elements,
          "sectors of each ring (>= 3: a joint resists bending about any axis)")
      .Min(3)
      .Max(32);
  s.Field("friction_angle", &FlatJointOptions::friction_angle,
          "bonded elements: shear strength cohesion + sigma tan(angle)")
      .Unit("deg")
      .Min(0)
      .Below(90);
  s.Field("residual_friction", &FlatJointOptions::residual_friction,
          "friction coefficient of unbonded elements")
      .Min(0);
  s.Field("slit_fraction", &FlatJointOptions::slit_fraction,
          "share of the bonded pairs installed as slits (unbonded faces that meet)")
      .Min(0)
      .Below(1);
  s.Field("slit_range", &FlatJointOptions::slit_range,
          "pairs beyond bond.interlocking_range up to this gap over the smaller radius get slits "
          "(joints of open faces)")
      .Min(0);
}

void GrainOptions::Describe(core::Schema<GrainOptions>& s) {
  s.Field("enabled", &GrainOptions::enabled, "grains and cement (false: every bond as in [bond])");
  s.Field("r_min", &GrainOptions::r_min, "smallest grain ellipsoid radii along x, y, z").Unit("m");
  s.Field("r_max", &GrainOptions::r_max, "largest grain ellipsoid radii along x, y, z").Unit("m");
  s.Field("orientation", &GrainOptions::orientation,
          "aligned: ellipsoid axes along x, y, z; random: turned at random (one layer: about z)");
  s.Field("spread", &GrainOptions::spread,
          "a grain bond's properties lie within +-spread of its grain's mean")
      .Min(0)
      .Below(1);
  s.Field("cement_factor", &GrainOptions::cement_factor,
          "C_f: cement strengths over the cementing grain's mean strengths")
      .Above(0);
}

void WeibullOptions::Describe(core::Schema<WeibullOptions>& s) {
  s.Field("scale", &WeibullOptions::scale, "eta0 of the grain means; 0: the [bond] value").Min(0);
  s.Field("shape", &WeibullOptions::shape, "m, the heterogeneity index (1e6: practically constant)")
      .Above(0);
}

void WeibullTables::Describe(core::Schema<WeibullTables>& s) {
  s.Table("normal_stiffness", &WeibullTables::normal_stiffness,
          "grain bond normal stiffness per area (Pa/m)");
  s.Table("shear_stiffness", &WeibullTables::shear_stiffness,
          "grain bond shear stiffness per area (Pa/m)");
  s.Table("tensile_strength", &WeibullTables::tensile_strength, "grain bond tensile strength (Pa)");
  s.Table("shear_strength", &WeibullTables::shear_strength, "grain bond shear strength (Pa)");
}

void LoadingOptions::Describe(core::Schema<LoadingOptions>& s) {
  s.Field("platen_velocity", &LoadingOptions::platen_velocity, "closing speed of the platens")
      .Unit("m/s")
      .Min(0);
  s.Field("strain_rate", &LoadingOptions::strain_rate,
          "instead of platen_velocity: closing speed over D (bdt) or L (uct)")
      .Unit("1/s")
      .Min(0);
  s.Field("jaws", &LoadingOptions::jaws, "bdt: flat platens or curved jaws");
  s.Field("jaw_angle", &LoadingOptions::jaw_angle, "curved jaws: arc 2 alpha")
      .Unit("deg")
      .Above(0)
      .Below(180);
  s.Field("jaw_radius", &LoadingOptions::jaw_radius, "curved jaws: radius over the disc radius")
      .Min(1);
  s.Field("platen_friction", &LoadingOptions::platen_friction,
          "friction between platens and particles")
      .Min(0);
  s.Field("stop_fraction", &LoadingOptions::stop_fraction,
          "stop once the load fell to this fraction of its peak (bdt: after the first macro crack)")
      .Above(0)
      .Below(1);
  s.Field("max_strain", &LoadingOptions::max_strain,
          "stop at this platen strain (closing over D or L)")
      .Above(0);
}

void TimeOptions::Describe(core::Schema<TimeOptions>& s) {
  s.Field("safety_factor", &TimeOptions::safety_factor, "time step over the critical one")
      .Above(0)
      .Max(1);
}

void MeasureOptions::Describe(core::Schema<MeasureOptions>& s) {
  s.Field("crack_length", &MeasureOptions::crack_length,
          "bdt: a macro crack is a cluster of broken bonds this long, over D")
      .Above(0)
      .Max(1);
  s.Field("lateral_band", &MeasureOptions::lateral_band,
          "uct: height of the mid-height band for the lateral strain, over L")
      .Above(0)
      .Max(1);
  s.Field("every", &MeasureOptions::every, "steps between measurement samples").Min(1);
}

void OutputOptions::Describe(core::Schema<OutputOptions>& s) {
  s.Field("history_every", &OutputOptions::history_every, "steps between history.csv rows").Min(1);
  s.Field("vtk_every", &OutputOptions::vtk_every,
          "steps between VTK particle files; 0: the last state only")
      .Min(0);
  s.Field("vtk", &OutputOptions::vtk, "write the particles, bonds and cracks as VTK (.vtu) files");
  s.Field("damage_png", &OutputOptions::damage_png,
          "bdt: write damage.png (fraction of lost bonds on the disc face)");
}

void SceneConfig::Describe(core::Schema<SceneConfig>& s) {
  s.Table("scene", &SceneConfig::scene, "the test", true);
  s.Table("specimen", &SceneConfig::specimen, "geometry and packing", true);
  s.Table("contact", &SceneConfig::contact, "particle contacts", true);
  s.Table("bond", &SceneConfig::bond,
          "the bonds: their law, stiffnesses and strengths (flat joint: tau_c is the cohesion)",
          true);
  s.Table("flat_joint", &SceneConfig::flat_joint,
          "bond.model = flat_joint: the joint's elements and their friction");
  s.Table("grains", &SceneConfig::grains, "heterogeneous rock: grains and cement");
  s.Table("weibull", &SceneConfig::weibull, "Weibull laws of the grains' mean bond properties");
  s.Table("loading", &SceneConfig::loading, "platens and stop rule (bdt, uct: their speed)");
  s.Table("time", &SceneConfig::time, "time step");
  s.Table("measure", &SceneConfig::measure, "how the readings are taken");
  s.Table("output", &SceneConfig::output, "what is written");
  s.Table("bars", &SceneConfig::bars, "shpb: the incident and transmitted bars and their gauges");
  s.Table("striker", &SceneConfig::striker, "shpb: the striker and its pulse");
  s.Table("recorder", &SceneConfig::recorder, "shpb: the gauge record");
}

namespace {

// Validate: the specimen holds particles.
void ValidateSize(const SceneConfig& c, core::TableChecker& check) {
  const double r = c.specimen.particle_radius;
  if (c.Disc() && c.specimen.thickness < 2 * r * (1 - 1e-9)) {
    check.Fail("specimen",
               fmt::format("specimen.thickness = {} m is thinner than one particle ({} m)",
                           c.specimen.thickness, 2 * r),
               "thickness >= 2 particle_radius for a disc");
  }
  if (!c.Disc() && c.specimen.length < 2 * r) {
    check.Fail("specimen", "missing or too small specimen.length",
               "length >= 2 particle_radius for a cylinder");
  }
}

// Validate: the contact and bond springs.
void ValidateSprings(const SceneConfig& c, core::TableChecker& check) {
  if (c.contact.model == "linear" && !(c.contact.normal_stiffness > 0)) {
    check.Fail("contact.normal_stiffness",
               "missing contact.normal_stiffness (the linear contact's spring)",
               "a stiffness > 0 N/m");
  }
  if (c.contact.model == "hertz_mindlin" && !(c.contact.youngs_modulus > 0)) {
    check.Fail("contact.youngs_modulus",
               "missing contact.youngs_modulus (the Hertz-Mindlin contact's material)",
               "the grains' Young's modulus > 0 Pa");
  }
  // Springs a thousand times apart or more: the soft one's force is swamped by the stiff one's
  // round-off as the pair rotates, and its strain energy (F^2 / 2 k A) with it.
  if (c.bond.normal_stiffness > 0 && !(c.bond.shear_stiffness >= 1e-3 * c.bond.normal_stiffness &&
                                       c.bond.shear_stiffness <= 1e3 * c.bond.normal_stiffness)) {
    check.Fail(
        "bond.shear_stiffness",
        fmt::format("bond.shear_stiffness = {} Pa/m against bond.normal_stiffness = {} Pa/m",
                    c.bond.shear_stiffness, c.bond.normal_stiffness),
        "a shear stiffness within a factor of 1000 of the normal one (rock: kn / ks of 1 to 4)");
  }
  if (!(c.contact.stiffness_ratio >= 1e-3 && c.contact.stiffness_ratio <= 1e3)) {
    check.Fail("contact.stiffness_ratio",
               fmt::format("contact.stiffness_ratio = {}", c.contact.stiffness_ratio),
               "kn / ks between 0.001 and 1000 (rock: 1 to 4)");
  }
}

// Validate: the platens, or the bars and the striker of a shpb scene.
void ValidateLoading(const SceneConfig& c, core::TableChecker& check) {
  const bool shpb = c.scene.kind == SceneKind::kShpb;
  if (!shpb && (c.loading.platen_velocity > 0) == (c.loading.strain_rate > 0)) {
    check.Fail("loading", "give one of loading.platen_velocity and loading.strain_rate",
               "one of the two, > 0");
  }
  if (shpb && (c.loading.platen_velocity > 0 || c.loading.strain_rate > 0)) {
    check.Fail("loading", "a platen speed in a shpb scene, where the bars load the specimen",
               "no loading.platen_velocity or strain_rate: [striker] velocity sets the load");
  }
  if (shpb && (c.bars.incident_gauge >= c.bars.incident_length ||
               c.bars.transmitted_gauge >= c.bars.transmitted_length)) {
    check.Fail(
        "bars",
        fmt::format("a gauge beyond its bar (incident {} m of {} m, transmitted {} m of {} m)",
                    c.bars.incident_gauge, c.bars.incident_length, c.bars.transmitted_gauge,
                    c.bars.transmitted_length),
        "gauges closer to the specimen than the bars are long");
  }
  if (shpb && c.bars.incident_gauge < c.striker.length) {
    check.Fail("bars",
               fmt::format("bars.incident_gauge = {} m is closer to the specimen than the striker "
                           "is long ({} m): the "
                           "incident and reflected pulses overlap at the gauge",
                           c.bars.incident_gauge, c.striker.length),
               "incident_gauge >= striker.length");
  }
  if (shpb && 2 * c.striker.rise_time > c.striker.PulseDuration(c.bars.WaveSpeed())) {
    check.Fail("striker",
               fmt::format("striker.rise_time = {} s with a {:.3g} s pulse", c.striker.rise_time,
                           c.striker.PulseDuration(c.bars.WaveSpeed())),
               "a rise and a fall that fit in the pulse (2 L / c)");
  }
}

// Validate: the packing, jaws, grains and flat joints chosen, and the particles across.
void ValidateChoices(const SceneConfig& c, core::TableChecker& check) {
  const double r = c.specimen.particle_radius;
  if (c.specimen.packing == Packing::kHcp && c.specimen.size_ratio != 1.0) {
    check.Fail("specimen",
               fmt::format("specimen.size_ratio = {} with an hcp packing of equal spheres",
                           c.specimen.size_ratio),
               "packing = \"random\" for unequal spheres");
  }
  if (!c.Disc() && c.loading.jaws == Jaws::kCurved) {
    check.Fail("loading", "curved jaws on a cylinder", "loading.jaws = \"flat\" for a cylinder");
  }
  if (c.grains.enabled) {
    const char* axis[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      const auto k = static_cast<std::size_t>(a);
      if (!(c.grains.r_min[k] > 0) || c.grains.r_max[k] < c.grains.r_min[k]) {
        check.Fail("grains",
                   fmt::format("grains.r_min[{}] = {} m and grains.r_max[{}] = {} m ({})", a,
                               c.grains.r_min[k], a, c.grains.r_max[k], axis[a]),
                   "0 < r_min <= r_max on each axis");
      }
    }
  }
  if (c.bond.model != "flat_joint" && c.flat_joint.slit_range > 0) {
    check.Fail("flat_joint.slit_range",
               fmt::format("flat_joint.slit_range = {} with bond.model = \"{}\"",
                           c.flat_joint.slit_range, c.bond.model),
               "slits are flat joints: bond.model = \"flat_joint\"");
  }
  if (c.flat_joint.radial_elements * c.flat_joint.angular_elements > FlatJointLaw::kMaxElements) {
    check.Fail("flat_joint.angular_elements",
               fmt::format("{} rings of {} sectors: {} elements", c.flat_joint.radial_elements,
                           c.flat_joint.angular_elements,
                           c.flat_joint.radial_elements * c.flat_joint.angular_elements),
               fmt::format("at most {} elements a joint", FlatJointLaw::kMaxElements));
  }
  if (c.specimen.diameter < 4 * r) {
    check.Fail("specimen",
               fmt::format("specimen.diameter = {} m holds fewer than 2 particles across",
                           c.specimen.diameter),
               "diameter >= 4 particle_radius");
  }
}

}  // namespace

void SceneConfig::Validate(core::TableChecker& check) const {
  ValidateSize(*this, check);
  ValidateSprings(*this, check);
  ValidateLoading(*this, check);
  ValidateChoices(*this, check);
}

}  // namespace rocklab::dem
