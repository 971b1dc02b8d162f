#include "dem/scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "core/error.hpp"
#include "dem/packing.hpp"
#include "dem/packing_cache.hpp"
#include "dem/plan.hpp"
#include "rock/uct_curve.hpp"

namespace rocklab::dem {

namespace {

Particles BuildPacking(const SceneConfig& c, PackingMemory memory, double& porosity) {
  const bool disc = c.Disc();
  const SpecimenOptions& s = c.specimen;
  if (s.packing == Packing::kHcp) {
    return disc ? HcpDisc(s.diameter, s.thickness, s.particle_radius, s.density)
                : HcpCylinder(s.diameter, s.length, s.particle_radius, s.density);
  }
  RandomPackingOptions o;
  o.region = disc ? Region::kDisc : Region::kCylinder;
  o.size = {s.diameter, disc ? s.thickness : s.length, 0};
  o.mean_radius = s.particle_radius;
  o.size_ratio = s.size_ratio;
  o.density = s.density;
  o.seed = s.seed;
  const double rmax = 2 * s.particle_radius * s.size_ratio / (1 + s.size_ratio);
  const bool one_layer = disc && s.thickness <= 2 * rmax * (1 + 1e-9);
  if (s.porosity > 0) {
    o.porosity = s.porosity;
  } else {
    // The count comes from a porosity near the one the contact number gives.
    o.contact_number = s.contact_number > 0 ? s.contact_number : (one_layer ? 3.5 : 5.0);
    o.porosity = one_layer ? 0.19 : 0.40;
  }
  PackingReport report;
  Particles p = CachedRandomPacking(o, &report, s.packing_cache, memory);
  porosity = report.porosity;
  return p;
}

// Drops the spheres that no bond holds (a random packing's rattlers), renumbering the bonds.
std::size_t RemoveFloaters(Particles& p, std::vector<Bond>& bonds) {
  std::vector<char> held(p.size(), 0);
  for (const Bond& b : bonds) {
    if (!b.slit) held[b.i] = held[b.j] = 1;
  }
  // A slit to a dropped sphere goes with it.
  std::erase_if(bonds, [&held](const Bond& b) { return !held[b.i] || !held[b.j]; });
  std::vector<std::uint32_t> index(p.size(), 0);
  Particles kept;
  kept.Reserve(static_cast<std::size_t>(std::count(held.begin(), held.end(), 1)));
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!held[k]) continue;
    index[k] = static_cast<std::uint32_t>(kept.Add(p.position[k], p.radius[k], 1.0));
    kept.mass.back() = p.mass[k];
    kept.inertia.back() = p.inertia[k];
    kept.grain.back() = p.grain[k];
    kept.flags.back() = p.flags[k];
  }
  const std::size_t removed = p.size() - kept.size();
  for (Bond& b : bonds) {
    b.i = index[b.i];
    b.j = index[b.j];
  }
  p = std::move(kept);
  return removed;
}

// Union-find of particles joined by broken bonds, with each cluster's extent in the disc face
// and its first break: a macro crack is a cluster whose bounding box in x-y has a diagonal of at
// least the set length, and it started where its first break was. A particle gets its node at
// its first break (4 B a sphere before that, not the 84 of a node each).
class CrackClusters {
 public:
  explicit CrackClusters(std::size_t n) : node_(n, kNoNode) {}
  // Adds a break (in time order); returns the diagonal of its cluster's extent.
  double Add(std::uint32_t i, std::uint32_t j, const Vec3& at) {
    const std::uint32_t a = Find(NodeOf(i)), b = Find(NodeOf(j));
    Node& r = nodes_[a];
    if (a != b) {
      const Node& o = nodes_[b];
      nodes_[b].parent = a;
      r.lo = {std::min(r.lo.x, o.lo.x), std::min(r.lo.y, o.lo.y), 0};
      r.hi = {std::max(r.hi.x, o.hi.x), std::max(r.hi.y, o.hi.y), 0};
      if (o.first < r.first) {
        r.first = o.first;
        r.origin = o.origin;
      }
    }
    if (r.first == kNone) {
      r.first = count_;
      r.origin = at;
    }
    ++count_;
    r.lo = {std::min(r.lo.x, at.x), std::min(r.lo.y, at.y), 0};
    r.hi = {std::max(r.hi.x, at.x), std::max(r.hi.y, at.y), 0};
    last_ = a;
    return std::hypot(r.hi.x - r.lo.x, r.hi.y - r.lo.y);
  }
  // Where the cluster of the last break added began.
  const Vec3& Origin() const { return nodes_[last_].origin; }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  static constexpr std::uint32_t kNoNode = static_cast<std::uint32_t>(-1);
  struct Node {
    std::uint32_t parent = 0;
    Vec3 lo{1e300, 1e300, 0}, hi{-1e300, -1e300, 0};
    std::size_t first = kNone;  // a root's: the index of its earliest break
    Vec3 origin;                // a root's: where that break was
  };
  std::uint32_t NodeOf(std::uint32_t particle) {
    if (node_[particle] == kNoNode) {
      node_[particle] = static_cast<std::uint32_t>(nodes_.size());
      Node fresh;
      fresh.parent = node_[particle];
      nodes_.push_back(fresh);
    }
    return node_[particle];
  }
  std::uint32_t Find(std::uint32_t k) {
    while (nodes_[k].parent != k) k = nodes_[k].parent = nodes_[nodes_[k].parent].parent;
    return k;
  }
  std::vector<std::uint32_t> node_;  // per particle: its node, kNoNode before its first break
  std::vector<Node> nodes_;
  std::size_t count_ = 0;
  std::uint32_t last_ = 0;
};

// The curved jaw's apex height along its normal so that it just touches the disc: the jaw of
// radius rj centred on the loading axis touches the spheres within its span, its flat shoulders
// (rj (1 - cos alpha) below the apex) those beyond.
double JawApex(const Particles& p, double rj, double half_angle, double sign) {
  double apex = 0;
  for (std::size_t k = 0; k < p.size(); ++k)
    apex = std::max(apex, sign * p.position[k].y + p.radius[k]);
  const double drop = rj * (1 - std::cos(half_angle));
  for (int it = 0; it < 50; ++it) {
    const double cy = apex - rj;  // the jaw's axis, along sign y
    double excess = -1e300;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double x = p.position[k].x, y = sign * p.position[k].y - cy;
      const double dist = std::hypot(x, y);
      if (dist > 0 && y / dist >= std::cos(half_angle)) {
        excess = std::max(excess, dist + p.radius[k] - rj);
      } else {
        excess = std::max(excess, sign * p.position[k].y + p.radius[k] - (apex - drop));
      }
    }
    if (std::abs(excess) < 1e-12 * rj) break;
    apex += excess;
  }
  return apex;
}

// Where the disc's first macro crack started, and whether that makes its peak a tensile strength.
void JudgeSplit(SceneResult& r, double radius) {
  if (!r.crack_origin) {
    r.warnings.push_back(
        "not a valid Brazilian test: no macro crack formed, so the peak stress is no tensile "
        "strength");
    return;
  }
  r.crack_start = std::abs(r.crack_origin->y) / radius;
  r.valid_split = *r.crack_start <= kCentralThird;
  if (!r.valid_split) {
    const bool contact = *r.crack_start >= 2 * kCentralThird;
    r.warnings.push_back(
        fmt::format("not a valid Brazilian test: the first macro crack started at |y|/R = {:.2f}, "
                    "{} (a tensile split "
                    "starts in the central third, |y|/R <= 1/3); the peak stress {}",
                    *r.crack_start, contact ? "under a jaw" : "between the centre and a jaw",
                    contact ? "reads the crushing of the contacts"
                            : "is not the tensile strength 2F / (pi D t) assumes"));
  }
}

}  // namespace

std::vector<double> BondDamage(const Engine& engine) {
  const std::size_t n = engine.particles().size();
  std::vector<std::uint32_t> total(n, 0);
  std::vector<double> lost(n, 0);
  for (std::size_t k = 0; k < engine.bond_count(); ++k) {
    const BondRecord b = engine.bond(k);
    if (b.slit) continue;
    total[b.i] += 1;
    total[b.j] += 1;
    if (b.broken != BreakMode::kNone) {
      lost[b.i] += 1;
      lost[b.j] += 1;
    }
  }
  for (std::size_t k = 0; k < n; ++k) lost[k] = total[k] > 0 ? lost[k] / total[k] : 0.0;
  return lost;
}

GrainLaws GrainLawsOf(const SceneConfig& c) {
  const auto law = [](const WeibullOptions& w, double bond) {
    return WeibullLaw{w.scale > 0 ? w.scale : bond, w.shape};
  };
  return {law(c.weibull.normal_stiffness, c.bond.normal_stiffness),
          law(c.weibull.shear_stiffness, c.bond.shear_stiffness),
          law(c.weibull.tensile_strength, c.bond.tensile_strength),
          law(c.weibull.shear_strength, c.bond.shear_strength)};
}

GrainSettings GrainSettingsOf(const SceneConfig& c) {
  const GrainOptions& g = c.grains;
  GrainSettings s;
  s.r_min = {g.r_min[0], g.r_min[1], g.r_min[2]};
  s.r_max = {g.r_max[0], g.r_max[1], g.r_max[2]};
  s.random_orientation = g.orientation == GrainOrientation::kRandom;
  s.spread = g.spread;
  s.cement_factor = g.cement_factor;
  return s;
}

ContactProperties ContactPropertiesOf(const SceneConfig& c) {
  const ContactOptions& o = c.contact;
  ContactProperties p{o.normal_stiffness, o.normal_stiffness / o.stiffness_ratio, o.friction,
                      o.viscous_damping};
  p.model = ContactModelIndex(o.model);
  p.youngs_modulus = o.youngs_modulus;
  p.poisson_ratio = o.poisson_ratio;
  p.restitution = o.restitution;
  return p;
}

BondLawChoice BondLawOf(const SceneConfig& c) {
  BondLawChoice law;
  law.model = c.bond.model;
  const FlatJointOptions& fj = c.flat_joint;
  law.flat_joint = {
      fj.radial_elements,   fj.angular_elements, fj.friction_angle * std::numbers::pi / 180.0,
      fj.residual_friction, fj.slit_fraction,    c.specimen.seed};
  return law;
}

Specimen BuildSpecimen(const SceneConfig& c, PackingMemory memory) {
  const bool disc = c.Disc();
  const SpecimenOptions& s = c.specimen;
  Specimen sp;
  sp.particles = BuildPacking(c, memory, sp.porosity);
  Particles& particles = sp.particles;
  if (particles.size() == 0) {
    throw core::InputError(core::Error{
        core::Location{{}, 0, 0, "specimen"}, "no sphere of particle_radius fits in the specimen",
        "a diameter and a thickness (bdt) or length (uct) of at least 2 particle_radius"});
  }
  BondProperties bp{c.bond.normal_stiffness, c.bond.shear_stiffness, c.bond.tensile_strength,
                    c.bond.shear_strength, c.bond.radius_multiplier};
  sp.bonds = BondNeighbours(particles, bp, c.bond.interlocking_range,
                            c.bond.model == "flat_joint" ? c.flat_joint.slit_range : 0.0);
  if (s.packing != Packing::kHcp) sp.floaters_removed = RemoveFloaters(particles, sp.bonds);
  if (s.packing == Packing::kHcp) {
    double solid = 0;
    for (const double rad : particles.radius)
      solid += 4.0 / 3.0 * std::numbers::pi * rad * rad * rad;
    const double volume =
        std::numbers::pi * s.diameter * s.diameter / 4 * (disc ? s.thickness : s.length);
    sp.porosity = 1 - solid / volume;
  }
  double rmax = 0;
  for (const double rad : particles.radius) rmax = std::max(rmax, rad);
  sp.one_layer = disc && s.thickness <= 2 * rmax * (1 + 1e-9);
  if (c.grains.enabled) {
    GrainSettings settings = GrainSettingsOf(c);
    settings.one_layer = sp.one_layer;
    const core::Rng root(s.seed);
    sp.grains = DrawGrains(particles, settings, GrainLawsOf(c), root);
    BondGrains(*sp.grains, particles, sp.bonds, settings, root);
  }
  return sp;
}

namespace {

// A cylinder's outer spheres of the mid-height band (measure.lateral_band), whose mean radial
// strain is the lateral strain.
struct LateralBand {
  std::vector<std::uint32_t> spheres;
  std::vector<double> r0;  // their radii from the axis at the start

  static LateralBand Of(const SceneConfig& c, const Particles& particles) {
    LateralBand band;
    double rmax = 0;
    for (const double rad : particles.radius) rmax = std::max(rmax, rad);
    for (std::size_t k = 0; k < particles.size(); ++k) {
      const Vec3& x = particles.position[k];
      const double rho = std::hypot(x.x, x.z);
      if (std::abs(x.y) <= 0.5 * c.measure.lateral_band * c.specimen.length &&
          rho >= 0.5 * c.specimen.diameter - 3 * rmax) {
        band.spheres.push_back(static_cast<std::uint32_t>(k));
        band.r0.push_back(rho);
      }
    }
    return band;
  }
  double Strain(const Particles& p) const {
    if (spheres.empty()) return 0.0;
    double sum = 0;
    for (std::size_t q = 0; q < spheres.size(); ++q) {
      const Vec3& x = p.position[spheres[q]];
      sum += (r0[q] - std::hypot(x.x, x.z)) / r0[q];
    }
    return sum / static_cast<double>(spheres.size());
  }
};

// The platens: curved jaws at their apex over the disc, or flat platens touching the outermost
// spheres along y; each closes at half the closing speed.
std::array<std::size_t, 2> AddPlatens(const SceneConfig& c, double half, Engine& engine) {
  const Particles& p = engine.particles();
  const double mu = c.loading.platen_friction;
  if (c.loading.jaws == Jaws::kCurved) {
    const double rj = c.loading.jaw_radius * 0.5 * c.specimen.diameter,
                 alpha = 0.5 * c.loading.jaw_angle * std::numbers::pi / 180.0;
    const double top = JawApex(p, rj, alpha, 1.0), bottom = -JawApex(p, rj, alpha, -1.0);
    return {
        engine.AddWall(Wall{{0, top, 0}, {0, -1, 0}, {0, -half, 0}, mu, rj, {0, 0, 1}, alpha}),
        engine.AddWall(Wall{{0, bottom, 0}, {0, 1, 0}, {0, half, 0}, mu, rj, {0, 0, 1}, alpha})};
  }
  double top = -1e300, bottom = 1e300;
  for (std::size_t q = 0; q < p.size(); ++q) {
    top = std::max(top, p.position[q].y + p.radius[q]);
    bottom = std::min(bottom, p.position[q].y - p.radius[q]);
  }
  return {engine.AddWall(Wall{{0, top, 0}, {0, -1, 0}, {0, -half, 0}, mu}),
          engine.AddWall(Wall{{0, bottom, 0}, {0, 1, 0}, {0, half, 0}, mu})};
}

// The test as it runs: the platens close at a set speed, or (shpb) are the bars' faces, moved by
// the bars; each step's breaks, peak, measurement samples and history rows.
class Loading {
 public:
  Loading(const SceneConfig& c, Engine& engine, LateralBand band, SceneResult& r)
      : c_(c),
        engine_(engine),
        r_(r),
        band_(std::move(band)),
        disc_(c.Disc()),
        gauge_(disc_ ? c.specimen.diameter : c.specimen.length),
        area_(disc_ ? std::numbers::pi * c.specimen.diameter * c.specimen.thickness / 2.0
                    : std::numbers::pi * c.specimen.diameter * c.specimen.diameter / 4.0),
        macro_(c.measure.crack_length * c.specimen.diameter),
        clusters_(engine.particles().size()) {
    const bool shpb = c.scene.kind == SceneKind::kShpb;
    velocity_ = shpb                            ? 0.0
                : c.loading.platen_velocity > 0 ? c.loading.platen_velocity
                                                : c.loading.strain_rate * gauge_;
    const auto [upper, lower] = AddPlatens(c, 0.5 * velocity_, engine);
    upper_ = upper;
    lower_ = lower;
    r.time_step = engine.time_step();
    // shpb: the bars run on the engine's step; the test lasts the pulse and a quarter more (the
    // specimen's unloading), and its clock is the recorder's (the incident gauge's travel time
    // on).
    if (shpb) {
      bar_.emplace(c.bars, c.striker, r.time_step);
      clock_ = c.bars.incident_gauge / c.bars.WaveSpeed();
    }
    max_steps_ = static_cast<std::uint64_t>(
        std::ceil(shpb ? 1.25 * c.striker.PulseDuration(c.bars.WaveSpeed()) / r.time_step
                       : c.loading.max_strain * gauge_ / velocity_ / r.time_step));
  }

  std::uint64_t max_steps() const { return max_steps_; }

  // One step of the test; whether a history row was written and whether the stop rule ends it.
  std::pair<bool, bool> Step() {
    if (bar_) {
      // The faces' forces of the last step set the bars' face velocities for this one.
      bar_->Step(front_, back_);
      engine_.SetWallVelocity(upper_, {0, -bar_->front_velocity(), 0});
      engine_.SetWallVelocity(lower_, {0, -bar_->back_velocity(), 0});
      closing_ += (bar_->front_velocity() - bar_->back_velocity()) * r_.time_step;
    }
    engine_.Step();
    if (!bar_) closing_ = engine_.time() * velocity_;
    front_ = engine_.WallForce(upper_);
    back_ = engine_.WallForce(lower_);
    const double force = 0.5 * (front_ + back_);
    const double stress = force / area_;
    CountBreaks(stress);
    if (force > peak_force_) {
      peak_force_ = force;
      r_.strain_at_peak = closing_ / gauge_;
    }
    // Failed: the load fell after bonds broke (a disc: after its first macro crack, so that the
    // seating of the jaws, a few bonds crushed under them, does not end the test).
    const bool failed = disc_ ? r_.crack_damage_stress.has_value() : tension_ + shear_ > 0;
    const bool stop = failed && peak_force_ > 0 && force < c_.loading.stop_fraction * peak_force_;
    const double strain = closing_ / gauge_;
    if (!disc_ && (engine_.steps() % static_cast<std::uint64_t>(c_.measure.every) == 0)) {
      m_stress_.push_back(stress);
      m_axial_.push_back(strain);
      m_lateral_.push_back(band_.Strain(engine_.particles()));
    }
    const bool row = engine_.steps() % static_cast<std::uint64_t>(c_.output.history_every) == 0;
    if (row || stop) r_.history.push_back(Row(force, stress, strain));
    return {row || stop, stop};
  }

  // The readings at the end: the peak, and a disc's split or a cylinder's moduli and crack
  // damage from its stress-strain record.
  void Finish() {
    if (bar_) r_.bar_signals = bar_->Gauges(c_.recorder);
    r_.peak_stress = peak_force_ / area_;
    r_.steps = engine_.steps();
    r_.breaks = engine_.breaks();
    if (disc_) {
      if (!r_.crack_damage_stress) {
        r_.notes.push_back(fmt::format(
            "no cluster of broken bonds reached {:.3g} m (measure.crack_length x D): no "
            "crack-damage stress",
            macro_));
      }
      JudgeSplit(r_, 0.5 * c_.specimen.diameter);
      return;
    }
    try {
      const rock::UctCurve u =
          rock::AnalyseUctCurve(m_stress_, m_axial_, m_lateral_, rock::CurveWindows{});
      r_.youngs_modulus = u.tangent_modulus;
      r_.poisson_ratio = u.poisson_ratio;
      r_.crack_damage_stress = u.crack_damage_stress;
      r_.notes.insert(r_.notes.end(), u.notes.begin(), u.notes.end());
    } catch (const core::InputError& e) {
      r_.notes.push_back(fmt::format("the stress-strain record cannot be read: {}", e.what()));
    }
  }

 private:
  // The step's breaks by mode; a disc's first cluster of them as long as measure.crack_length
  // x D is its first macro crack (the crack-damage stress).
  void CountBreaks(double stress) {
    const auto& breaks = engine_.breaks();
    for (; seen_ < breaks.size(); ++seen_) {
      const BreakEvent& e = breaks[seen_];
      (e.mode == BreakMode::kTension ? tension_ : shear_)++;
      if (disc_ && !r_.crack_damage_stress &&
          clusters_.Add(e.particle_i, e.particle_j, e.position) >= macro_) {
        r_.crack_damage_stress = stress;
        r_.crack_damage_time = e.time + clock_;
        r_.crack_origin = clusters_.Origin();
      }
    }
  }

  HistoryRow Row(double force, double stress, double strain) const {
    HistoryRow h;
    h.time = engine_.time() + clock_;
    h.displacement = closing_;
    h.force = force;
    h.front_force = front_;
    h.back_force = back_;
    h.stress = stress;
    h.strain = strain;
    if (!disc_) {
      h.lateral_strain = band_.Strain(engine_.particles());
      h.volumetric_strain = h.strain + 2 * h.lateral_strain;
    }
    h.broken_tension = tension_;
    h.broken_shear = shear_;
    h.energies = engine_.energies();
    return h;
  }

  const SceneConfig& c_;
  Engine& engine_;
  SceneResult& r_;
  LateralBand band_;
  bool disc_;
  double gauge_, area_, macro_;
  CrackClusters clusters_;
  double velocity_ = 0.0, clock_ = 0.0;
  std::size_t upper_ = 0, lower_ = 0;
  std::optional<SplitBar> bar_;
  std::uint64_t max_steps_ = 0;
  std::vector<double> m_stress_, m_axial_, m_lateral_;  // the measurement samples
  double peak_force_ = 0.0, closing_ = 0.0, front_ = 0.0, back_ = 0.0;
  std::size_t tension_ = 0, shear_ = 0, seen_ = 0;
};

// What the specimen is made of: floaters, porosity, grains, bonds and slits.
void Describe(const Specimen& sp, const Engine& engine, SceneResult& r) {
  r.floaters_removed = sp.floaters_removed;
  r.porosity = sp.porosity;
  if (sp.grains) {
    r.grains = sp.grains->grains.size();
    r.grain_bonds = sp.grains->grain_bonds;
    r.cement_bonds = sp.grains->cement_bonds;
  }
  r.particles = engine.particles().size();
  // The bond law decides which pairs are slits (flat_joint.slit_fraction): counted from it.
  for (std::size_t k = 0; k < engine.bond_count(); ++k)
    r.slit_joints += engine.bond(k).slit ? 1 : 0;
  r.bonds = engine.bond_count() - r.slit_joints;
  r.contact_number =
      r.particles > 0 ? 2.0 * static_cast<double>(r.bonds) / static_cast<double>(r.particles) : 0;
}

// Gives the set-up's freed blocks (the packing's work arrays, the bond list) back to the system.
// glibc keeps freed blocks inside its heap resident, and it serves large arrays from the heap once
// its mmap threshold has risen after the first large free: a 500,000-sphere disc held 100 B a
// sphere more while it stepped than its arrays need.
void ReturnFreedMemory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

const char* ProgressName(const SceneConfig& c) {
  if (c.scene.kind == SceneKind::kShpb) return c.Disc() ? "dem shpb disc" : "dem shpb cylinder";
  return c.Disc() ? "dem bdt" : "dem uct";
}

}  // namespace

SceneResult RunScene(const SceneConfig& c, core::Progress& progress, const SceneObserver& observe,
                     PackingMemory memory) {
  SceneResult r;
  const ScenePlan plan = PlanScene(c);
  CheckLoading(c, plan);
  r.quasi_static = plan.quasi_static;
  r.strain_per_wave_crossing = plan.strain_per_crossing;
  if (!plan.quasi_static) {
    r.notes.push_back(
        fmt::format("not quasi-static: the platens add {:.2g} strain while a stress wave crosses "
                    "the specimen once "
                    "(at most {:.0e} for a quasi-static reading); the strength reads high",
                    plan.strain_per_crossing, kMaxStrainPerCrossing));
  }
  Specimen sp = BuildSpecimen(c, memory);
  LateralBand band = c.Disc() ? LateralBand{} : LateralBand::Of(c, sp.particles);
  EngineOptions eo;
  eo.local_damping = c.contact.damping;
  eo.safety_factor = c.time.safety_factor;
  eo.bond_law = BondLawOf(c);
  Engine engine(std::move(sp.particles), std::move(sp.bonds), ContactPropertiesOf(c), eo);
  ReturnFreedMemory();
  Describe(sp, engine, r);
  Loading loading(c, engine, std::move(band), r);
  progress.Start(ProgressName(c), loading.max_steps());
  while (engine.steps() < loading.max_steps()) {
    const auto [row, stop] = loading.Step();
    if (row) progress.Advance(static_cast<std::uint64_t>(c.output.history_every));
    if (row && progress.Stopped()) {
      r.stopped_early = true;
      break;
    }
    if (observe && c.output.vtk_every > 0 &&
        engine.steps() % static_cast<std::uint64_t>(c.output.vtk_every) == 0)
      observe(engine, Observed::kDuring);
    if (stop) {
      r.stop_rule = true;
      break;
    }
  }
  progress.Finish();
  if (observe) observe(engine, Observed::kLast);
  loading.Finish();
  return r;
}

}  // namespace rocklab::dem
