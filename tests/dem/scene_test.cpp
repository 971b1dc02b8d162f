// Random packing, curved jaws, the scenes' readings and the VTK output (issue 5).
#include "dem/scene.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <regex>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "dem/engine.hpp"
#include "dem/packing.hpp"
#include "dem/vtk.hpp"

namespace rocklab::dem::scene_test {
namespace {

constexpr double kR = 0.4e-3;

// Every sphere wholly inside the disc, no two overlapping (to 1e-9 of a radius).
void ExpectInsideWithoutOverlap(const Particles& p, double R, double half_thickness,
                                bool one_layer) {
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3& x = p.position[k];
    EXPECT_LE(std::hypot(x.x, x.y) + p.radius[k], R * (1 + 1e-9)) << k;
    if (one_layer) {
      EXPECT_EQ(x.z, 0.0);
    } else {
      EXPECT_LE(std::abs(x.z) + p.radius[k], half_thickness * (1 + 1e-9)) << k;
    }
  }
  const std::vector<Bond> touching = BondNeighbours(p, BondProperties{1, 1, 1, 1, 1}, 0.0);
  for (const Bond& b : touching) {
    EXPECT_GE(Norm(p.position[b.j] - p.position[b.i]),
              (p.radius[b.i] + p.radius[b.j]) * (1 - 1e-9));
  }
}

// A random packing of spheres of mean radius kR and size ratio 1.5 in `region` of `size`.
RandomPackingOptions Random(Region region, const Vec3& size, double porosity) {
  RandomPackingOptions o;
  o.region = region;
  o.size = size;
  o.mean_radius = kR;
  o.size_ratio = 1.5;
  o.porosity = porosity;
  return o;
}

// Radius expansion to a target porosity: the solid area of a one-layer disc is (1 - n) pi R^2
// by construction (radii scaled to it), less the overlaps taken away after the DEM stage
// (at most 1 % of the radii); the radii stay within [r_min, r_max] of size_ratio 1.5 and mean
// kR (r_min = 2 kR / (1 + 1.5)); the same seed gives the same packing, another seed another.
TEST(RandomPacking, OneLayerDiscReachesItsPorosity) {
  RandomPackingOptions o = Random(Region::kDisc, {16e-3, 2 * kR, 0}, 0.2);
  PackingReport report;
  const Particles p = RandomPacking(o, &report);
  EXPECT_TRUE(report.one_layer);
  ExpectInsideWithoutOverlap(p, 8e-3, kR, true);
  double area = 0;
  for (const double r : p.radius) area += std::numbers::pi * r * r;
  const double porosity = 1 - area / (std::numbers::pi * 8e-3 * 8e-3);
  EXPECT_NEAR(porosity, report.porosity, 1e-12);
  EXPECT_NEAR(porosity, 0.2, 0.02 * 0.8);  // (1 - n) shrinks by at most 2 x the 1 % radius cut
  const double rmin = 2 * kR / 2.5, rmax = 1.5 * rmin;
  for (const double r : p.radius) {
    EXPECT_GE(r, 0.98 * rmin);
    EXPECT_LE(r, rmax * (1 + 1e-9));
  }
  const Particles again = RandomPacking(o);
  ASSERT_EQ(again.size(), p.size());
  for (std::size_t k = 0; k < p.size(); ++k) EXPECT_EQ(again.position[k].x, p.position[k].x);
  o.seed = 2;
  const Particles other = RandomPacking(o);
  EXPECT_NE(other.position[0].x, p.position[0].x);
}

// Radius expansion to a contact number in 3-D: the DEM stage stops growing once the spheres
// touch 5 others on average; after the overlaps are taken away, the pairs that touched are left
// within the default interlocking range (1 % of the smaller radius) but for those next to a
// sphere shrunk for a larger overlap elsewhere: the bonds found give at least 90 % of the target.
TEST(RandomPacking, CylinderReachesItsContactNumber) {
  // The pairs within 1 % of a radius of touching after the relaxation are 0.79-1.00 of the
  // contacts the growth counted over seeds 1-8 (a property of the packing, not of one seed): each
  // seed at least 0.75 of them, their mean over six seeds at least 0.9.
  double bonded = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    RandomPackingOptions o = Random(Region::kCylinder, {6e-3, 6e-3, 0}, 0.4);
    o.contact_number = 5.0;
    o.seed = seed;
    PackingReport report;
    const Particles p = RandomPacking(o, &report);
    EXPECT_FALSE(report.one_layer);
    EXPECT_GE(report.contact_number, 5.0);
    EXPECT_LT(report.contact_number, 5.3);
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Vec3& x = p.position[k];
      EXPECT_LE(std::hypot(x.x, x.z) + p.radius[k], 3e-3 * (1 + 1e-9));
      EXPECT_LE(std::abs(x.y) + p.radius[k], 3e-3 * (1 + 1e-9));
    }
    const std::vector<Bond> bonds = BondNeighbours(p, BondProperties{1, 1, 1, 1, 1}, 0.01);
    const double per_sphere =
        2.0 * static_cast<double>(bonds.size()) / static_cast<double>(p.size());
    EXPECT_GE(per_sphere, 0.75 * 5.0) << "seed " << seed;
    bonded += per_sphere / 6;
  }
  EXPECT_GE(bonded, 0.9 * 5.0);
}

// A porosity denser than the spheres can jam at is refused, naming the key.
TEST(RandomPacking, PorosityPastJammingIsRefused) {
  // Porosity 0.08: an area fraction of 0.92, above the densest random disc packings (about 0.85).
  const RandomPackingOptions o = Random(Region::kDisc, {10e-3, 2 * kR, 0}, 0.08);
  try {
    RandomPacking(o);
    FAIL() << "a porosity past jamming was accepted";
  } catch (const core::InputError& e) {
    ASSERT_EQ(e.errors().size(), 1u);
    EXPECT_EQ(e.errors()[0].where.key, "specimen.porosity") << e.what();
    EXPECT_NE(std::string(e.what()).find("jamming"), std::string::npos) << e.what();
  }
}

// A curved jaw of radius Rj: a held sphere on its axis plane at depth Rj - dist feels
// kn (r - (Rj - dist)) along the line to the jaw's axis; a sphere off the jaw's arc, clear of its
// flat shoulder (0.045 Rj + 0.94 r from it), feels none; a sphere pushed into the shoulder feels
// kn times its overlap along the jaw's normal.
TEST(Walls, CurvedJawPushesAlongItsRadius) {
  const double Rj = 10e-3, alpha = 10.0 * std::numbers::pi / 180.0;
  Particles p;
  // The jaw's axis at the origin (apex at y = Rj); sphere 0 at 5 degrees from the apex, its
  // surface 1 um through the jaw; sphere 1 at 20 degrees, as deep, but off the 2 x 10 degree arc.
  const double dist = Rj - kR + 1e-6;
  for (const double deg : {5.0, 20.0}) {
    const double a = deg * std::numbers::pi / 180.0;
    p.Add({dist * std::sin(a), dist * std::cos(a), 0}, kR, 2650);
  }
  // Sphere 2 at 30 degrees, 2 um into the shoulder y = Rj cos(10 degrees).
  const double shoulder = Rj * std::cos(alpha);
  p.Add({Rj * std::sin(30.0 * std::numbers::pi / 180.0), shoulder - kR + 2e-6, 0}, kR, 2650);
  p.flags[0] = p.flags[1] = p.flags[2] = kFixed;
  ContactProperties c{1e6, 4e5, 0.5, 0.0};
  EngineOptions o;
  o.contacts = false;
  o.check_energy = false;  // the spheres start in the jaw: energy no boundary put in
  Engine e(p, {}, c, o);
  const std::size_t jaw = e.AddWall(Wall{{0, Rj, 0}, {0, -1, 0}, {}, 0.5, Rj, {0, 0, 1}, alpha});
  try {
    e.SetTimeStep(1e-7);
    e.Step();
  } catch (const std::exception& x) {
    FAIL() << x.what();
  }
  const double a = 5.0 * std::numbers::pi / 180.0;
  const double f = 1e6 * 1e-6;
  EXPECT_NEAR(e.particles().force[0].x, -f * std::sin(a), 1e-9 * f);
  EXPECT_NEAR(e.particles().force[0].y, -f * std::cos(a), 1e-9 * f);
  EXPECT_EQ(e.particles().force[1].x, 0.0);
  EXPECT_EQ(e.particles().force[1].y, 0.0);
  EXPECT_NEAR(e.particles().force[2].x, 0.0, 1e-12);
  EXPECT_NEAR(e.particles().force[2].y, -2 * f, 1e-6 * f);
  EXPECT_NEAR(e.WallForce(jaw), f * std::cos(a) + 2 * f, 1e-6 * f);
}

SceneConfig SmallDisc() {
  SceneConfig c;
  c.scene.kind = SceneKind::kBdt;
  c.specimen.diameter = 16e-3;
  c.specimen.thickness = 2 * kR * 1.2;
  c.specimen.particle_radius = kR;
  c.specimen.packing = rocklab::dem::Packing::kRandom;
  c.specimen.size_ratio = 1.5;
  c.contact.normal_stiffness = 7.5e6;
  c.bond = {1.5e13, 6e12, 10e6, 20e6, 1.0, 0.01};
  c.loading.platen_velocity = 0.2;
  c.loading.jaws = Jaws::kCurved;
  c.loading.max_strain = 0.02;
  c.output.history_every = 10;
  return c;
}

// The disc's crack-damage stress is the stress when a cluster of broken bonds joined through
// shared particles first spans crack_length x D in the disc face: recomputed here from the
// break events by brute force (connected components by search, their bounding boxes) and
// compared with the scene's union-find, as is the crack's origin (its cluster's first break).
TEST(Scenes, DiscCrackDamageAtTheFirstMacroCrack) {
  SceneConfig c = SmallDisc();
  core::NullProgress progress;
  const SceneResult r = RunScene(c, progress);
  ASSERT_TRUE(r.crack_damage_stress.has_value());
  ASSERT_TRUE(r.crack_damage_time.has_value());
  EXPECT_LE(*r.crack_damage_stress, r.peak_stress * (1 + 1e-12));
  const double length = c.measure.crack_length * c.specimen.diameter;
  std::optional<double> first;
  Vec3 origin;
  for (std::size_t upto = 1; upto <= r.breaks.size() && !first; ++upto) {
    // Components of the breaks 0..upto-1, joined when they share a particle.
    std::vector<int> component(upto, -1);
    for (std::size_t s = 0; s < upto && !first; ++s) {
      if (component[s] >= 0) continue;
      std::vector<std::size_t> members{s}, stack{s};
      component[s] = static_cast<int>(s);
      while (!stack.empty()) {
        const BreakEvent& a = r.breaks[stack.back()];
        stack.pop_back();
        for (std::size_t t = 0; t < upto; ++t) {
          const BreakEvent& b = r.breaks[t];
          if (component[t] >= 0) continue;
          if (a.particle_i == b.particle_i || a.particle_i == b.particle_j ||
              a.particle_j == b.particle_i || a.particle_j == b.particle_j) {
            component[t] = static_cast<int>(s);
            members.push_back(t);
            stack.push_back(t);
          }
        }
      }
      double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
      for (const std::size_t m : members) {
        x0 = std::min(x0, r.breaks[m].position.x);
        x1 = std::max(x1, r.breaks[m].position.x);
        y0 = std::min(y0, r.breaks[m].position.y);
        y1 = std::max(y1, r.breaks[m].position.y);
      }
      if (std::hypot(x1 - x0, y1 - y0) >= length) {
        first = r.breaks[upto - 1].time;
        origin = r.breaks[*std::min_element(members.begin(), members.end())].position;
      }
    }
  }
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(*first, *r.crack_damage_time) << r.breaks.size() << " breaks";
  // The crack's origin: the earliest break of that cluster.
  ASSERT_TRUE(r.crack_origin.has_value());
  EXPECT_EQ(r.crack_origin->x, origin.x);
  EXPECT_EQ(r.crack_origin->y, origin.y);
}

// The default time step (0.8 of the critical one) reads what half of it reads: the crack-damage
// stress within 1 % and the peak within 2 % on this disc, whose peak comes with its first macro
// crack (docs/dem.md, "The default time step": 0.1-1.5 % over the synthetic scenes), in 1.6 x
// fewer steps.
TEST(Scenes, DefaultTimeStepReadsAsHalfTheCriticalStep) {
  SceneConfig c = SmallDisc();
  core::NullProgress progress;
  ASSERT_EQ(c.time.safety_factor, 0.8);
  const SceneResult fast = RunScene(c, progress);
  c.time.safety_factor = 0.5;
  const SceneResult fine = RunScene(c, progress);
  ASSERT_TRUE(fast.crack_damage_stress.has_value());
  ASSERT_TRUE(fine.crack_damage_stress.has_value());
  EXPECT_NEAR(*fast.crack_damage_stress, *fine.crack_damage_stress,
              0.01 * *fine.crack_damage_stress);
  EXPECT_NEAR(fast.peak_stress, fine.peak_stress, 0.02 * fine.peak_stress);
  EXPECT_NEAR(fast.time_step, 1.6 * fine.time_step, 1e-9 * fine.time_step);
  EXPECT_LT(static_cast<double>(fast.steps), 0.7 * static_cast<double>(fine.steps));
}

// The cylinder's readings: E, nu and the crack-damage stress from the mid-height band's lateral
// strain by rock/uct_curve.hpp. The volumetric strain eps_ax + 2 eps_lat of the history peaks
// (its reversal) at the crack-damage stress, before the peak stress; nu of a bonded packing lies
// between 0 and 0.5; E equals the history's own slope of stress over axial strain between 45 %
// and 55 % of the peak within 10 % (a second estimate from the coarser history samples).
TEST(Scenes, CylinderModulusPoissonAndVolumetricReversal) {
  SceneConfig c;
  c.scene.kind = SceneKind::kUct;
  c.specimen.diameter = 8e-3;
  c.specimen.length = 16e-3;
  c.specimen.particle_radius = kR;
  c.specimen.packing = rocklab::dem::Packing::kRandom;
  c.specimen.size_ratio = 1.5;
  c.contact.normal_stiffness = 7.5e6;
  c.bond = {1.5e13, 6e12, 10e6, 20e6, 1.0, 0.01};
  c.loading.strain_rate = 10;
  c.loading.stop_fraction = 0.7;
  c.output.history_every = 20;
  core::NullProgress progress;
  const SceneResult r = RunScene(c, progress);
  ASSERT_TRUE(r.youngs_modulus && r.poisson_ratio && r.crack_damage_stress)
      << (r.notes.empty() ? "" : r.notes[0]);
  EXPECT_GT(*r.poisson_ratio, 0.0);
  EXPECT_LT(*r.poisson_ratio, 0.5);
  EXPECT_LT(*r.crack_damage_stress, r.peak_stress);
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  std::size_t ip = 0;
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    if (r.history[i].stress > r.history[ip].stress) ip = i;
  }
  for (std::size_t i = 0; i <= ip; ++i) {
    const HistoryRow& h = r.history[i];
    if (h.stress < 0.45 * r.peak_stress || h.stress > 0.55 * r.peak_stress) continue;
    sx += h.strain;
    sy += h.stress;
    sxx += h.strain * h.strain;
    sxy += h.strain * h.stress;
    n += 1;
  }
  ASSERT_GE(n, 3);
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  EXPECT_NEAR(*r.youngs_modulus, slope, 0.1 * slope);
  // The largest volumetric strain of the history before the peak sits at about the crack-damage
  // stress (within the 1 % running-mean window of the reading and the history's sampling).
  std::size_t iv = 0;
  for (std::size_t i = 0; i <= ip; ++i) {
    if (r.history[i].volumetric_strain > r.history[iv].volumetric_strain) iv = i;
  }
  EXPECT_NEAR(r.history[iv].stress, *r.crack_damage_stress, 0.03 * r.peak_stress);
}

// The VTK file holds one vertex per particle with the positions, radii and damage it was given,
// and the damage is each particle's fraction of lost bonds.
TEST(Vtk, ParticlesRoundTrip) {
  SceneConfig c = SmallDisc();
  core::NullProgress progress;
  std::string vtu;
  std::vector<double> damage;
  std::size_t n = 0, broken_ends = 0;
  Particles last;
  RunScene(c, progress, [&](const Engine& e, Observed) {
    last = e.particles();
    damage = BondDamage(e);
    vtu = ParticlesVtu(e.particles(), damage, {}, VtkEncoding::kAscii);
    n = e.particles().size();
    std::vector<int> total(n, 0), lost(n, 0);
    for (std::size_t q = 0; q < e.bond_count(); ++q) {
      const Bond b = e.bond(q);
      ++total[b.i];
      ++total[b.j];
      if (b.broken != BreakMode::kNone) {
        ++lost[b.i];
        ++lost[b.j];
        broken_ends += 2;
      }
    }
    for (std::size_t k = 0; k < n; ++k)
      EXPECT_DOUBLE_EQ(damage[k], total[k] ? double(lost[k]) / total[k] : 0.0);
  });
  ASSERT_GT(broken_ends, 0u);
  // Read back as a VTK reader would: the piece's counts, then every DataArray by its Name, with
  // as many values as points times components.
  const auto attribute = [](const std::string& tag, const std::string& name) {
    const std::size_t at = tag.find(" " + name + "=\"");
    if (at == std::string::npos) return std::string();
    const std::size_t from = at + name.size() + 3;
    return tag.substr(from, tag.find('"', from) - from);
  };
  const std::size_t piece = vtu.find("<Piece ");
  ASSERT_NE(piece, std::string::npos);
  const std::string piece_tag = vtu.substr(piece, vtu.find('>', piece) - piece);
  EXPECT_EQ(attribute(piece_tag, "NumberOfPoints"), std::to_string(n));
  EXPECT_EQ(attribute(piece_tag, "NumberOfCells"), std::to_string(n));
  std::map<std::string, std::vector<double>> arrays;
  for (std::size_t at = vtu.find("<DataArray "); at != std::string::npos;
       at = vtu.find("<DataArray ", at + 1)) {
    const std::string tag = vtu.substr(at, vtu.find('>', at) - at);
    const std::string components = attribute(tag, "NumberOfComponents");
    std::istringstream values(
        vtu.substr(vtu.find('>', at) + 1, vtu.find("</DataArray>", at) - vtu.find('>', at) - 1));
    std::vector<double>& a = arrays[attribute(tag, "Name")];
    for (double v; values >> v;) a.push_back(v);
    EXPECT_EQ(a.size(), n * (components.empty() ? 1 : std::stoul(components)))
        << attribute(tag, "Name");
  }
  for (const char* name : {"radius", "velocity", "angular_velocity", "grain", "damage", "position",
                           "connectivity", "offsets", "types"}) {
    EXPECT_EQ(arrays.count(name), 1u) << name;
  }
  ASSERT_EQ(last.size(), n);
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_NEAR(arrays["damage"][k], damage[k], 1e-6);
    EXPECT_NEAR(arrays["radius"][k], last.radius[k], 1e-8 * last.radius[k]);  // 9 digits written
    EXPECT_NEAR(arrays["position"][3 * k + 1], last.position[k].y, 1e-8 * c.specimen.diameter);
    EXPECT_EQ(arrays["connectivity"][k], static_cast<double>(k));
    EXPECT_EQ(arrays["offsets"][k], static_cast<double>(k + 1));
    EXPECT_EQ(arrays["types"][k], 1.0);  // VTK_VERTEX
  }
  const std::string pvd = VtkCollection({{0.5, "a.vtu"}, {1.0, "b.vtu"}});
  EXPECT_NE(pvd.find("timestep=\"1\" file=\"b.vtu\""), std::string::npos);
}

// The binary file's radius array decoded as VTK's zlib layout says (UInt64 block count, block
// size, last partial size, compressed sizes, then the zlib blocks) gives the radii to the bit;
// tests/python/test_vtk.py reads the files with the VTK library itself.
TEST(Vtk, BinaryArraysDecodeToTheExactValues) {
  Particles p;
  for (int k = 0; k < 5000; ++k)  // 40,000 bytes of radii: two blocks, the last partial
    p.Add({0.001 * k, 0, 0}, 1e-4 * (1 + 1e-3 * k + 1e-9 * k * k), 2650);
  const std::string vtu = ParticlesVtu(p, std::vector<double>(p.size(), 0.0));
  const std::size_t tag = vtu.find("Name=\"radius\"");
  const std::size_t at = vtu.find("offset=\"", tag) + 8;
  const std::size_t offset = std::stoul(vtu.substr(at, vtu.find('"', at) - at));
  const char* data = vtu.data() + vtu.find("<AppendedData encoding=\"raw\">\n_") + 31 + offset;
  std::uint64_t head[3];
  std::memcpy(head, data, sizeof head);
  ASSERT_EQ(head[0], 2u);
  EXPECT_EQ(head[1], 32768u);
  EXPECT_EQ(head[2], 5000u * 8 - 32768u);
  std::uint64_t packed[2];
  std::memcpy(packed, data + sizeof head, sizeof packed);
  std::vector<double> radius(p.size());
  auto* out = reinterpret_cast<Bytef*>(radius.data());
  const char* block = data + sizeof head + sizeof packed;
  for (int b = 0; b < 2; ++b) {
    uLongf size = b == 0 ? head[1] : head[2];
    ASSERT_EQ(uncompress(out, &size, reinterpret_cast<const Bytef*>(block), packed[b]), Z_OK);
    out += size;
    block += packed[b];
  }
  EXPECT_EQ(radius, p.radius);
}

}  // namespace
}  // namespace rocklab::dem::scene_test
