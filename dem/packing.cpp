#include "dem/packing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "dem/engine.hpp"
#include "dem/neighbours.hpp"

namespace rocklab::dem {

namespace {

// hcp lattice points of spacing 2r with layers along `axis` (0 x, 1 y, 2 z) inside a box
// centred on the origin of half sizes h; `keep` decides per sphere centre.
template <class Keep>
Particles Hcp(double r, double density, const Vec3& h, int axis, Keep keep) {
  ROCKLAB_CHECK(r > 0, "hcp packing needs a positive radius");
  const double d = 2 * r, row = d * std::sqrt(0.75), layer = d * std::sqrt(2.0 / 3.0);
  // Lattice coordinates (a, b, c): a along the first in-layer axis, b the second, c across.
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double hs[3] = {h.x, h.y, h.z};
  const int na = static_cast<int>(std::ceil(hs[u] / d)) + 1,
            nb = static_cast<int>(std::ceil(hs[v] / row)) + 1,
            nc = static_cast<int>(std::ceil(hs[axis] / layer)) + 1;
  Particles p;
  for (int c = -nc; c <= nc; ++c) {
    for (int b = -nb; b <= nb; ++b) {
      for (int a = -na; a <= na; ++a) {
        const int parity_c = ((c % 2) + 2) % 2, parity_b = ((b % 2) + 2) % 2;
        double q[3];
        q[u] = (a + 0.5 * parity_b + 0.5 * parity_c) * d;
        q[v] = (b + parity_c / 3.0) * row;
        q[axis] = c * layer;
        const Vec3 x{q[0], q[1], q[2]};
        if (keep(x)) p.Add(x, r, density);
      }
    }
  }
  return p;
}

// The specimen as a region for sphere centres: inside, and the push back in.
struct Domain {
  Region region;
  double radius = 0, half = 0;  // disc and cylinder: R, half thickness or length
  Vec3 box;                     // block: half sizes
  bool one_layer = false;

  double Volume() const {
    switch (region) {
      case Region::kDisc:
        return one_layer ? std::numbers::pi * radius * radius
                         : std::numbers::pi * radius * radius * 2 * half;
      case Region::kCylinder:
        return std::numbers::pi * radius * radius * 2 * half;
      case Region::kBlock:
        return 8 * box.x * box.y * box.z;
    }
    return 0;
  }
  // Moves the centre x of a sphere of radius r inside; returns how far it was outside.
  double Confine(Vec3& x, double r) const {
    double out = 0;
    const auto clamp = [&out](double& v, double limit) {
      const double lim = std::max(0.0, limit);
      if (std::abs(v) > lim) {
        out = std::max(out, std::abs(v) - lim);
        v = std::copysign(lim, v);
      }
    };
    const auto round = [&out](double& a, double& b, double limit) {
      const double lim = std::max(0.0, limit), h = std::hypot(a, b);
      if (h > lim) {
        out = std::max(out, h - lim);
        a *= lim / h;
        b *= lim / h;
      }
    };
    switch (region) {
      case Region::kDisc:
        round(x.x, x.y, radius - r);
        if (one_layer)
          x.z = 0;
        else
          clamp(x.z, half - r);
        break;
      case Region::kCylinder:
        round(x.x, x.z, radius - r);
        clamp(x.y, half - r);
        break;
      case Region::kBlock:
        clamp(x.x, box.x - r);
        clamp(x.y, box.y - r);
        clamp(x.z, box.z - r);
        break;
    }
    return out;
  }
  Vec3 Sample(core::Rng& rng, double r) const {
    Vec3 x;
    switch (region) {
      case Region::kDisc:
      case Region::kCylinder: {
        const double a = 2 * std::numbers::pi * rng.Uniform(),
                     s = (radius - r) * std::sqrt(rng.Uniform());
        const double along = (one_layer ? 0.0 : rng.Uniform(-1, 1) * std::max(0.0, half - r));
        x = region == Region::kDisc ? Vec3{s * std::cos(a), s * std::sin(a), along}
                                    : Vec3{s * std::cos(a), along, s * std::sin(a)};
        break;
      }
      case Region::kBlock:
        x = {rng.Uniform(-1, 1) * (box.x - r), rng.Uniform(-1, 1) * (box.y - r),
             rng.Uniform(-1, 1) * (box.z - r)};
        break;
    }
    return x;
  }
};

// The relaxation's loose porosities (the sweeps reach them in a few hundred), the DEM's growth
// and relaxation steps, and the least mean shrink accepted after it (1 %).
constexpr double kLoose3d = 0.45, kLooseOneLayer = 0.25;
constexpr int kGrowSteps = 2000, kRelaxSteps = 6000, kGrowLimit = 40000;
constexpr double kShrinkLimit = 0.99;

// Gauss-Seidel sweeps at the present radii until no overlap (pair or boundary) exceeds `tol` or
// `limit` sweeps, each pair parted by push_factor x its overlap; returns the largest overlap of
// the last sweep.
double Relax(Particles& p, const Domain& domain, NeighbourList& list, double tol, int limit,
             int& sweeps, double push_factor) {
  double worst = 0;
  for (int s = 0; s < limit; ++s) {
    if (list.Stale(p)) list.Build(p);
    worst = 0;
    for (const auto& [i, j] : list.pairs()) {
      Vec3 d = p.position[j] - p.position[i];
      const double dist = Norm(d);
      const double overlap = p.radius[i] + p.radius[j] - dist;
      if (overlap <= 0) continue;
      worst = std::max(worst, overlap);
      const Vec3 n = dist > 0 ? (1.0 / dist) * d : Vec3{1, 0, 0};
      const Vec3 push = (0.5 * push_factor * overlap) * n;
      p.position[i] -= push;
      p.position[j] += push;
    }
    for (std::size_t k = 0; k < p.size(); ++k)
      worst = std::max(worst, domain.Confine(p.position[k], p.radius[k]));
    ++sweeps;
    if (worst <= tol) break;
  }
  return worst;
}

Domain MakeDomain(const RandomPackingOptions& o, double rmax) {
  Domain domain;
  domain.region = o.region;
  switch (o.region) {
    case Region::kDisc:
      domain.radius = 0.5 * o.size.x;
      domain.half = 0.5 * o.size.y;
      domain.one_layer = o.size.y <= 2 * rmax * (1 + 1e-9);
      break;
    case Region::kCylinder:
      domain.radius = 0.5 * o.size.x;
      domain.half = 0.5 * o.size.y;
      break;
    case Region::kBlock:
      domain.box = 0.5 * o.size;
      break;
  }
  return domain;
}

double SphereVolume(double r, bool planar) {
  return planar ? std::numbers::pi * r * r : 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

// The radii, uniform in [rmin, rmax], as many as the target solid volume (area for one layer)
// holds by the radii's moments, scaled to fill it exactly.
std::vector<double> DrawRadii(const RandomPackingOptions& o, const Domain& domain, double rmin,
                              double rmax, core::Rng& rng) {
  const bool planar = domain.one_layer;
  const double solid = (1 - o.porosity) * domain.Volume();
  const double span = rmax - rmin;
  const double moment =
      planar
          ? (span > 0 ? (rmax * rmax * rmax - rmin * rmin * rmin) / (3 * span) : rmin * rmin)
          : (span > 0 ? (std::pow(rmax, 4) - std::pow(rmin, 4)) / (4 * span) : std::pow(rmin, 3));
  const double each = planar ? std::numbers::pi * moment : 4.0 / 3.0 * std::numbers::pi * moment;
  const auto n = static_cast<std::size_t>(std::llround(solid / each));
  if (n == 0) {
    throw core::InputError(
        core::Error{core::Location{{}, 0, 0, "specimen"},
                    "no sphere of particle_radius fits in the specimen at this porosity",
                    "a specimen larger than its particles"});
  }
  std::vector<double> radii(n);
  double sum = 0;
  for (double& r : radii) {
    r = rmin + span * rng.Uniform();
    sum += SphereVolume(r, planar);
  }
  const double scale = std::pow(solid / sum, planar ? 0.5 : 1.0 / 3.0);
  for (double& r : radii) r *= scale;
  return radii;
}

[[noreturn]] void ThrowDoesNotFit(const RandomPackingOptions& o, std::size_t n, double rmax,
                                  double worst) {
  const double thinnest = o.region == Region::kBlock ? std::min({o.size.x, o.size.y, o.size.z})
                                                     : std::min(o.size.x, o.size.y);
  const bool across = o.region != Region::kBlock && o.size.x <= o.size.y;
  throw core::InputError(core::Error{
      core::Location{{},
                     0,
                     0,
                     o.region == Region::kBlock  ? "specimen"
                     : across                    ? "specimen.diameter"
                     : o.region == Region::kDisc ? "specimen.thickness"
                                                 : "specimen.length"},
      fmt::format("the random packing cannot place {} spheres of up to {:.3g} m in a specimen "
                  "{:.3g} m across its thinnest side "
                  "(overlaps of {:.2g} radii left): {:.2g} of the largest spheres there",
                  n, rmax, thinnest, worst / o.mean_radius, thinnest / (2 * rmax)),
      "a specimen at least 4 of its largest spheres across, a smaller particle_radius, or a "
      "larger specimen.porosity"});
}

// Dropped at random at half size, grown by Gauss-Seidel relaxation up to the radius factor g0
// (a loose porosity, below which the sweeps crawl); the spheres do not fit when overlaps stay.
Particles GrowByRelaxation(const RandomPackingOptions& o, const Domain& domain,
                           const std::vector<double>& radii, double g0, double rmax, core::Rng& rng,
                           int& sweeps) {
  Particles p;
  constexpr double kStart = 0.5;
  for (const double r : radii) p.Add(domain.Sample(rng, r), kStart * g0 * r, o.density);
  NeighbourList list(0.3 * o.mean_radius);
  constexpr int kStages = 16;
  double worst = 0;
  for (int stage = 1; stage <= kStages; ++stage) {
    const double f = g0 * (kStart + (1 - kStart) * stage / kStages);
    for (std::size_t k = 0; k < radii.size(); ++k) p.radius[k] = f * radii[k];
    list.Build(p);  // the radii grew: pairs may have come within reach
    const bool last = stage == kStages;
    // Pushed a little past contact, so that the sweeps do not crawl towards it.
    worst = Relax(p, domain, list, (last ? 1e-3 : 1e-2) * o.mean_radius, last ? 5000 : 200, sweeps,
                  1.02);
  }
  if (!(worst <= 1e-3 * o.mean_radius)) ThrowDoesNotFit(o, radii.size(), rmax, worst);
  return p;
}

// The specimen's container as frictionless walls.
void AddContainer(Engine& e, const Domain& domain) {
  const auto flat = [&e](Vec3 at, Vec3 normal) { e.AddWall(Wall{at, normal, {}, 0.0}); };
  switch (domain.region) {
    case Region::kDisc:
      e.AddWall(Wall{{domain.radius, 0, 0}, {-1, 0, 0}, {}, 0.0, domain.radius, {0, 0, 1}});
      if (!domain.one_layer) {
        flat({0, 0, domain.half}, {0, 0, -1});
        flat({0, 0, -domain.half}, {0, 0, 1});
      }
      break;
    case Region::kCylinder:
      e.AddWall(Wall{{domain.radius, 0, 0}, {-1, 0, 0}, {}, 0.0, domain.radius, {0, 1, 0}});
      flat({0, domain.half, 0}, {0, -1, 0});
      flat({0, -domain.half, 0}, {0, 1, 0});
      break;
    case Region::kBlock:
      for (int axis = 0; axis < 3; ++axis) {
        const auto component = [axis](Vec3& v) -> double& {
          return axis == 0 ? v.x : axis == 1 ? v.y : v.z;
        };
        for (const double side : {-1.0, 1.0}) {
          Vec3 at, normal, box = domain.box;
          component(at) = side * component(box);
          component(normal) = -side;
          flat(at, normal);
        }
      }
      break;
  }
}

// What the DEM stage reached.
struct DemStage {
  double shrink = 1.0, contacts = 0.0;
  int steps = 0;
  double growth_s = 0, relaxation_s = 0;  // wall time
};

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The radii grown in the DEM from g0 to 1 (or until contact_number contacts per sphere, the
// radii then scaled to the factor reached), then relaxed until the motion has died down against
// the springs' energy. Returns the contacts per sphere; `p` gets the positions.
double GrowByDem(const RandomPackingOptions& o, const Domain& domain, std::vector<double>& radii,
                 double g0, Particles& p, DemStage& stage) {
  int& steps = stage.steps;
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = radii.size();
  Particles q;
  for (std::size_t k = 0; k < n; ++k) {
    q.Add(p.position[k], radii[k], o.density);
    q.radius[k] = p.radius[k];
  }
  const double kn = 1e7;  // N/m; the packing's geometry does not depend on it
  EngineOptions eo;
  eo.local_damping = 0.7;
  eo.skin = 0.2 * o.mean_radius;
  eo.check_energy = false;
  Engine e(std::move(q), {}, ContactProperties{kn, 0.0, 0.0, 0.0}, eo);
  AddContainer(e, domain);
  Particles& ep = e.particles();
  double grown = 0, f = g0, contacts = 0;
  const double rate = (1 - g0) / kGrowSteps;  // radius factor per step
  const bool by_contacts = o.contact_number > 0;
  for (int s = 1; by_contacts ? s <= kGrowLimit : s <= kGrowSteps; ++s, ++steps) {
    f = by_contacts ? g0 + rate * s : g0 + (1 - g0) * s / kGrowSteps;
    for (std::size_t k = 0; k < n; ++k) ep.radius[k] = f * radii[k];
    grown += rate * o.mean_radius * o.size_ratio;
    if (grown > 0.2 * eo.skin) {
      e.RadiiChanged();
      grown = 0;
    }
    e.Step();
    if (by_contacts && s % 50 == 0) {
      contacts = 2.0 * static_cast<double>(e.touching_pairs()) / static_cast<double>(n);
      if (contacts >= o.contact_number) break;
    }
  }
  if (by_contacts && contacts < o.contact_number) {
    throw core::InputError(core::Error{
        core::Location{{}, 0, 0, "specimen.contact_number"},
        fmt::format("specimen.contact_number = {}: the packing reached {:.3g} contacts per sphere",
                    o.contact_number, contacts),
        domain.one_layer ? "at most about 3.8 for one layer" : "at most about 5.8 in 3-D"});
  }
  if (by_contacts) {
    for (double& r : radii) r *= f;
  }
  e.RadiiChanged();
  stage.growth_s = SecondsSince(t0);
  const auto t1 = std::chrono::steady_clock::now();
  for (int s = 0; s < kRelaxSteps; ++s, ++steps) {
    e.Step();
    const Energies& en = e.energies();
    if (s > 100 && en.kinetic < 1e-4 * en.contact) break;
  }
  if (!by_contacts)
    contacts = 2.0 * static_cast<double>(e.touching_pairs()) / static_cast<double>(n);
  stage.relaxation_s = SecondsSince(t1);
  for (std::size_t k = 0; k < n; ++k) {
    p.position[k] = ep.position[k];
    p.radius[k] = radii[k];
  }
  return contacts;
}

[[noreturn]] void ThrowJammed(const RandomPackingOptions& o, bool planar, double shrink,
                              int steps) {
  throw core::InputError(core::Error{
      core::Location{
          {}, 0, 0, o.contact_number > 0 ? "specimen.contact_number" : "specimen.porosity"},
      fmt::format("{}: the packing is compressed past jamming: taking its overlaps away "
                  "shrinks the radii by {:.3g} "
                  "on average after {} steps",
                  o.contact_number > 0
                      ? fmt::format("specimen.contact_number = {}", o.contact_number)
                      : fmt::format("specimen.porosity = {}", o.porosity),
                  1 - shrink, steps),
      planar ? "a larger porosity or a smaller contact number (one layer of size_ratio 1.5 "
               "jams near porosity 0.16 away "
               "from its rim; a small disc, whose rim leaves a looser ring, higher)"
             : "a larger porosity or a smaller contact number (3-D of size_ratio 1.5 jams near "
               "porosity 0.37 in the bulk; "
               "its walls leave looser layers: a disc 7 spheres thick jammed between 0.38 and "
               "0.39)"});
}

// The overlaps left (the locked-in stress) go by shrinking each sphere by half its largest
// overlap (and by all of its overlap with a wall): no pair overlaps after, and the pairs that
// touched are left within that much of contact, where the bonds find them. Returns the mean
// radius factor.
double ShrinkOverlaps(const Domain& domain, const Particles& p, std::vector<double>& radii) {
  const std::size_t n = radii.size();
  NeighbourList touching(0.0);
  touching.Build(p);
  std::vector<double> cut(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    Vec3 x = p.position[k];
    cut[k] = domain.Confine(x, radii[k]);
  }
  for (const auto& [i, j] : touching.pairs()) {
    const double overlap = radii[i] + radii[j] - Norm(p.position[j] - p.position[i]);
    cut[i] = std::max(cut[i], 0.5 * overlap);
    cut[j] = std::max(cut[j], 0.5 * overlap);
  }
  double lost = 0, before = 0;
  for (std::size_t k = 0; k < n; ++k) {
    before += radii[k];
    radii[k] -= cut[k] * (1 + 1e-9);
    lost += cut[k];
  }
  return 1 - lost / before;
}

// Masses at the final radii, and the spheres ordered by a cell grid of one mean diameter.
Particles CellOrdered(const Particles& p, const std::vector<double>& radii, double mean_radius,
                      double density) {
  const std::size_t n = radii.size();
  const double cell = 2 * mean_radius;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::vector<std::array<long, 3>> key(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& x = p.position[k];
    key[k] = {std::lround(std::floor(x.z / cell)), std::lround(std::floor(x.y / cell)),
              std::lround(std::floor(x.x / cell))};
  }
  std::stable_sort(order.begin(), order.end(),
                   [&key](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  Particles out;
  for (const std::size_t k : order) out.Add(p.position[k], radii[k], density);
  return out;
}

}  // namespace

Particles RandomPacking(const RandomPackingOptions& o, PackingReport* report) {
  ROCKLAB_CHECK(o.mean_radius > 0 && o.size_ratio >= 1,
                "random packing needs a positive radius and size_ratio >= 1");
  const double rmin = 2 * o.mean_radius / (1 + o.size_ratio), rmax = o.size_ratio * rmin;
  const Domain domain = MakeDomain(o, rmax);
  const bool planar = domain.one_layer;
  core::Rng rng = core::Rng(o.seed).Stream("packing");
  std::vector<double> radii = DrawRadii(o, domain, rmin, rmax, rng);
  // Grown by relaxation to a loose porosity, then to the target by DEM: frictionless contacts
  // in the specimen's container while the radii grow, and relaxation under local damping.
  const double loose = std::max(o.porosity, planar ? kLooseOneLayer : kLoose3d);
  const double g0 = std::pow((1 - loose) / (1 - o.porosity), 1.0 / (planar ? 2.0 : 3.0));
  int sweeps = 0;
  const auto t0 = std::chrono::steady_clock::now();
  Particles p = GrowByRelaxation(o, domain, radii, g0, rmax, rng, sweeps);
  const double sweeps_s = SecondsSince(t0);
  DemStage dem;
  if (o.porosity < loose || o.contact_number > 0) {
    dem.contacts = GrowByDem(o, domain, radii, g0, p, dem);
    dem.shrink = ShrinkOverlaps(domain, p, radii);
    if (dem.shrink < kShrinkLimit) ThrowJammed(o, planar, dem.shrink, dem.steps);
  }
  if (report) {
    double filled = 0;
    for (const double r : radii) filled += SphereVolume(r, planar);
    report->porosity = 1 - filled / domain.Volume();
    report->shrink = dem.shrink;
    report->sweeps = sweeps;
    report->steps = dem.steps;
    report->contact_number = dem.contacts;
    report->one_layer = planar;
    report->sweeps_s = sweeps_s;
    report->growth_s = dem.growth_s;
    report->relaxation_s = dem.relaxation_s;
  }
  return CellOrdered(p, radii, o.mean_radius, o.density);
}

Particles HcpDisc(double diameter, double thickness, double r, double density) {
  const double R = 0.5 * diameter, t = 0.5 * thickness;
  return Hcp(r, density, {R, R, t}, 2, [=](const Vec3& x) {
    return x.x * x.x + x.y * x.y <= (R - r) * (R - r) && std::abs(x.z) <= t - r + 1e-12 * r;
  });
}

Particles HcpCylinder(double diameter, double length, double r, double density) {
  const double R = 0.5 * diameter, l = 0.5 * length;
  return Hcp(r, density, {R, l, R}, 1, [=](const Vec3& x) {
    return x.x * x.x + x.z * x.z <= (R - r) * (R - r) && std::abs(x.y) <= l - r + 1e-12 * r;
  });
}

std::vector<Bond> BondNeighbours(const Particles& p, const BondProperties& props,
                                 double interlocking_range, double slit_range) {
  double rmin = 1e300;
  for (const double r : p.radius) rmin = std::min(rmin, r);
  NeighbourList list(std::max(interlocking_range, slit_range) * rmin + 1e-9 * rmin);
  list.Build(p);
  std::vector<Bond> bonds;
  for (const auto& [i, j] : list.pairs()) {
    const double gap = Norm(p.position[j] - p.position[i]) - p.radius[i] - p.radius[j];
    const double smaller = std::min(p.radius[i], p.radius[j]);
    if (gap <= interlocking_range * smaller + 1e-9 * rmin) {
      bonds.push_back(Bond::Make(i, j, p.radius[i], p.radius[j], props));
    } else if (gap <= slit_range * smaller + 1e-9 * rmin) {
      Bond b = Bond::Make(i, j, p.radius[i], p.radius[j], props);
      b.slit = true;
      b.gap = static_cast<float>(gap);
      bonds.push_back(b);
    }
  }
  return bonds;
}

}  // namespace rocklab::dem
