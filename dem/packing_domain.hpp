// The random packing's specimen as a region for sphere centres (dem/packing.cpp and its DEM
// stage, dem/packing_dem.cpp): its volume, the push back inside, the walls' push on a sphere
// reaching through them, and random centres inside.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/rng.hpp"
#include "dem/packing.hpp"
#include "dem/vec3.hpp"

namespace rocklab::dem {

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
  // How far a sphere of radius r at x reaches through the walls, as the vector that pushes it
  // back (a sum over the walls it crosses, each along the wall's normal); `depth2` gets the sum
  // of the squared depths.
  Vec3 Push(const Vec3& x, double r, double& depth2) const {
    Vec3 push;
    depth2 = 0;
    const auto flat = [&](double v, double limit, double& to) {
      const double over = std::abs(v) + r - limit;
      if (over > 0) {
        to -= std::copysign(over, v);
        depth2 += over * over;
      }
    };
    const auto round = [&](double a, double b, double& pa, double& pb) {
      const double h = std::sqrt(a * a + b * b), over = h + r - radius;
      if (over > 0 && h > 0) {
        pa -= over * a / h;
        pb -= over * b / h;
        depth2 += over * over;
      }
    };
    switch (region) {
      case Region::kDisc:
        round(x.x, x.y, push.x, push.y);
        if (!one_layer) flat(x.z, half, push.z);
        break;
      case Region::kCylinder:
        round(x.x, x.z, push.x, push.z);
        flat(x.y, half, push.y);
        break;
      case Region::kBlock:
        flat(x.x, box.x, push.x);
        flat(x.y, box.y, push.y);
        flat(x.z, box.z, push.z);
        break;
    }
    return push;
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

}  // namespace rocklab::dem
