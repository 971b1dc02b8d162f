#include "dic/speckle.hpp"

#include <algorithm>
#include <cmath>

#include "core/rng.hpp"

namespace rocklab::dic {

SpecklePattern::SpecklePattern(const SpeckleOptions& o, double margin) : o_(o) {
  cell_ = 4.0 * o.dot_sigma;
  origin_ = -margin;
  cols_ = static_cast<int>(std::ceil((o.width + 2 * margin) / cell_)) + 1;
  rows_ = static_cast<int>(std::ceil((o.height + 2 * margin) / cell_)) + 1;
  cells_.resize(static_cast<std::size_t>(cols_) * rows_);
  core::Rng rng = core::Rng(o.seed).Stream("speckle");
  const double area = (o.width + 2 * margin) * (o.height + 2 * margin);
  const auto dots = static_cast<std::size_t>(o.density * area / (9.0 * o.dot_sigma * o.dot_sigma));
  for (std::size_t k = 0; k < dots; ++k) {
    const double x = origin_ + rng.Uniform() * (o.width + 2 * margin);
    const double y = origin_ + rng.Uniform() * (o.height + 2 * margin);
    const int cx = static_cast<int>((x - origin_) / cell_);
    const int cy = static_cast<int>((y - origin_) / cell_);
    cells_[static_cast<std::size_t>(cy) * cols_ + cx].push_back({x, y});
  }
}

double SpecklePattern::Intensity(double x, double y) const {
  const int cx = static_cast<int>(std::floor((x - origin_) / cell_));
  const int cy = static_cast<int>(std::floor((y - origin_) / cell_));
  const double inv = 1.0 / (2.0 * o_.dot_sigma * o_.dot_sigma);
  double sum = 0.0;
  for (int j = cy - 1; j <= cy + 1; ++j) {
    if (j < 0 || j >= rows_) continue;
    for (int i = cx - 1; i <= cx + 1; ++i) {
      if (i < 0 || i >= cols_) continue;
      for (const auto& c : cells_[static_cast<std::size_t>(j) * cols_ + i]) {
        const double dx = x - c[0], dy = y - c[1];
        sum += std::exp(-(dx * dx + dy * dy) * inv);
      }
    }
  }
  return o_.background + o_.contrast * (1.0 - std::exp(-sum));
}

Image SpecklePattern::Render(const DisplacementField& u, std::uint64_t frame,
                             const CrackOpening* crack) const {
  Image image;
  image.width = o_.width;
  image.height = o_.height;
  image.bit_depth = o_.bit_depth;
  image.pixels.resize(static_cast<std::size_t>(o_.width) * o_.height);
  const int s = o_.supersample;
  const double top = o_.bit_depth == 16 ? 65535.0 : 255.0;
  // x = X + u(X) + jump: the fixed point X <- x - u(X) - jump, with the jump's side fixed.
  const auto solve = [&u](double px, double py, double jump, double& X, double& Y) {
    X = px;
    Y = py;
    for (int it = 0; it < 30; ++it) {
      const auto d = u(X, Y);
      const double nx = px - d[0] - jump, ny = py - d[1];
      const bool done = std::abs(nx - X) < 1e-12 && std::abs(ny - Y) < 1e-12;
      X = nx;
      Y = ny;
      if (done) break;
    }
  };
#pragma omp parallel for schedule(static)
  for (int y = 0; y < o_.height; ++y) {
    core::Rng noise =
        core::Rng(o_.seed).Stream("noise", frame).Stream("row", static_cast<std::uint64_t>(y));
    for (int x = 0; x < o_.width; ++x) {
      double sum = 0.0;
      for (int j = 0; j < s; ++j) {
        for (int i = 0; i < s; ++i) {
          const double px = x - 0.5 + (i + 0.5) / s;
          const double py = y - 0.5 + (j + 0.5) / s;
          double X = 0, Y = 0;
          solve(px, py, 0.0, X, Y);
          if (crack != nullptr && crack->opening > 0 && Y >= crack->y0 && Y <= crack->y1) {
            // The faces of this row in the deformed frame; between them is the gap.
            const double face = crack->x + u(crack->x, Y)[0];
            if (std::abs(px - face) < 0.5 * crack->opening) {
              sum += crack->intensity;
              continue;
            }
            solve(px, py, px < face ? -0.5 * crack->opening : 0.5 * crack->opening, X, Y);
          }
          sum += Intensity(X, Y);
        }
      }
      double v = o_.full_scale * sum / (s * s);
      if (o_.noise > 0) v += o_.noise * noise.Normal();
      image.pixels[static_cast<std::size_t>(y) * o_.width + x] =
          static_cast<float>(std::clamp(std::round(v), 0.0, top));
    }
  }
  return image;
}

DisplacementField Translation(double ux, double uy) {
  return [ux, uy](double, double) { return std::array<double, 2>{ux, uy}; };
}

DisplacementField Rotation(double a, double cx, double cy) {
  const double c = std::cos(a), s = std::sin(a);
  return [=](double x, double y) {
    const double dx = x - cx, dy = y - cy;
    return std::array<double, 2>{c * dx - s * dy - dx, s * dx + c * dy - dy};
  };
}

DisplacementField HomogeneousStrain(double exx, double eyy, double exy, double cx, double cy) {
  return [=](double x, double y) {
    const double dx = x - cx, dy = y - cy;
    return std::array<double, 2>{exx * dx + exy * dy, exy * dx + eyy * dy};
  };
}

DisplacementField Sinusoid(double amplitude, double wavelength) {
  return [=](double x, double) {
    return std::array<double, 2>{amplitude * std::sin(2 * 3.14159265358979323846 * x / wavelength),
                                 0.0};
  };
}

DisplacementField BrazilianDisc(double cx, double cy, double radius, double tensile_strain,
                                double nu) {
  // sigma_t = 2P / (pi D) = P / (pi R) per unit thickness, so k = P / (pi E) = eps_t R (px).
  const double k = tensile_strain * radius;
  const double uniform = (1 - nu) * k / radius;  // sigma_0 (1 - nu) / E with sigma_0 = P / (pi R)
  struct Load {
    double lx, ly, dx, dy;  // load point and inward unit direction
  };
  const Load loads[2] = {{cx, cy - radius, 0.0, 1.0}, {cx, cy + radius, 0.0, -1.0}};
  return [=](double x, double y) {
    double ux = uniform * (x - cx), uy = uniform * (y - cy);
    for (const Load& l : loads) {
      const double rx = x - l.lx, ry = y - l.ly;
      const double r = std::max(std::hypot(rx, ry), 1e-9 * radius);
      const double px = -l.dy, py = l.dx;  // the direction of increasing theta at theta = 0
      const double theta = std::atan2(rx * px + ry * py, rx * l.dx + ry * l.dy);
      const double c = std::cos(theta), s = std::sin(theta), lr = std::log(r / radius);
      const double ur = -k * (2 * c * lr + (1 - nu) * theta * s);
      const double ut = k * (2 * s * lr - (1 - nu) * theta * c + (1 + nu) * s);
      // e_r = cos d + sin d_perp, e_theta = -sin d + cos d_perp.
      ux += ur * (c * l.dx + s * px) + ut * (-s * l.dx + c * px);
      uy += ur * (c * l.dy + s * py) + ut * (-s * l.dy + c * py);
    }
    return std::array<double, 2>{ux, uy};
  };
}

}  // namespace rocklab::dic
