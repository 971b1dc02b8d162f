// The virtual Split-Hopkinson bar (the dem `shpb` scene) reduced by the code that reduces a
// measured test (shpb/reduce.hpp): issue 9's checks against the specimen's own quasi-static
// modulus and the true forces on its faces.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "core/csv.hpp"
#include "core/progress.hpp"
#include "dem/config.hpp"
#include "dem/scene.hpp"
#include "dem/shpb_reduction.hpp"
#include "shpb/config.hpp"
#include "shpb/record.hpp"
#include "shpb/reduce.hpp"

namespace rocklab {
namespace {

// An elastic cylinder (bonds that cannot break) of about 1,700 random spheres, D 8 mm, L 16 mm.
std::string Cylinder(const std::string& scene, const std::string& loading, double damping) {
  return "[scene]\n" + scene +
         "\n[specimen]\ndiameter = 0.008\nlength = 0.016\nparticle_radius = 0.0004\npacking = "
         "\"random\"\nsize_ratio = 1.5\nseed = 1\n"
         "[contact]\nnormal_stiffness = 1.2e7\nstiffness_ratio = 2.5\nfriction = 0.5\ndamping = " +
         std::to_string(damping) +
         "\n[bond]\nnormal_stiffness = 1.5e13\nshear_stiffness = 6.0e12\ntensile_strength = "
         "1e12\nshear_strength = 1e12\n"
         "[loading]\nplaten_friction = 0.5\n" +
         loading + "[output]\nhistory_every = 5\n";
}

dem::SceneConfig Parse(const std::string& text) {
  return core::ParseConfig<dem::SceneConfig>(core::ConfigDocument::Parse(text, "scene.toml"));
}

// Least-squares slope of y on x over the points with lo <= y <= hi before y's maximum.
double Slope(const std::vector<double>& x, const std::vector<double>& y, double lo, double hi) {
  const auto top = static_cast<std::size_t>(std::max_element(y.begin(), y.end()) - y.begin());
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < top; ++i) {
    if (y[i] < lo || y[i] > hi) continue;
    n += 1, sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

struct Reduced {
  dem::SceneResult run;
  shpb::ReduceResult reduced;
};

Reduced RunAndReduce(const dem::SceneConfig& c) {
  core::NullProgress progress;
  Reduced out{dem::RunScene(c, progress), {}};
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rocklab_virtual_shpb_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const dem::BarSignals& s = *out.run.bar_signals;
  const std::vector<core::CsvOutColumn> columns = {
      {"time_s", s.time}, {"incident", s.incident}, {"transmitted", s.transmitted}};
  core::WriteCsv(dir / "signals.csv", columns);
  core::WriteFileAtomic(dir / "shpb.toml",
                        core::ConfigToToml(dem::ShpbReduction(c, "signals.csv")));
  const auto config = core::LoadConfig<shpb::ShpbConfig>(dir / "shpb.toml");
  out.reduced = shpb::Reduce(config, shpb::LoadRecord(config));
  std::filesystem::remove_all(dir);
  return out;
}

// The reduced stress against the true forces on the faces (the scene's history, on the same
// clock): once the specimen is in equilibrium, from half the peak on, the worst ratio of the
// 1-wave stress to the true back face's, and of the 2-wave stress to the true front face's.
struct FaceCheck {
  int compared = 0;
  double worst_back = 0, worst_front = 0;
};

FaceCheck AgainstFaces(const Reduced& d, double area) {
  const double peak = d.reduced.peak_stress;
  std::vector<double> t, back, front;
  for (const auto& h : d.run.history)
    t.push_back(h.time), back.push_back(h.back_force / area), front.push_back(h.front_force / area);
  FaceCheck out;
  for (std::size_t i = 0; i < d.reduced.time.size(); ++i) {
    const double ti = d.reduced.time[i];
    if (ti > d.reduced.time_of_peak || d.reduced.stress[i] < 0.5 * peak || ti < t.front() ||
        ti > t.back())
      continue;
    const auto j = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), ti) - t.begin());
    if (j == 0 || j >= t.size()) continue;
    const double f = (ti - t[j - 1]) / (t[j] - t[j - 1]);
    const double true_back = back[j - 1] + f * (back[j] - back[j - 1]);
    const double true_front = front[j - 1] + f * (front[j] - front[j - 1]);
    out.worst_back = std::max(out.worst_back, std::abs(d.reduced.stress_1wave[i] / true_back - 1));
    out.worst_front =
        std::max(out.worst_front, std::abs(d.reduced.stress_2wave[i] / true_front - 1));
    ++out.compared;
  }
  return out;
}

const char* kBars =
    "[bars]\nincident_length = 2.0\ntransmitted_length = 1.5\nincident_gauge = "
    "1.0\ntransmitted_gauge = 0.5\n";
const char* kStriker =
    "[striker]\nlength = 0.3\nvelocity = 2.0\nrise_time = 40e-6\n[recorder]\nsample_rate = "
    "10e6\n";
constexpr double kArea = 0.25 * 3.141592653589793 * 0.008 * 0.008;

// The modulus that `rocklab shpb reduce` reads from the virtual bar's gauges (slope of stress
// on strain between 20 and 70 % of the peak) against the same specimen's quasi-static one
// (between platens at 10 /s, heavily damped): within 5 % (issue 9). Stress on the 1-wave
// (transmitted) force, strain from the 1-wave strain rate, as the reduction's default.
TEST(VirtualShpb, ElasticSpecimenGivesItsQuasiStaticModulus) {
  const auto quasi =
      Parse(Cylinder("kind = \"uct\"\n", "strain_rate = 10\nmax_strain = 0.0015\n", 0.7));
  core::NullProgress progress;
  const dem::SceneResult q = dem::RunScene(quasi, progress);
  std::vector<double> qs, qe;
  for (const auto& h : q.history) qs.push_back(h.stress), qe.push_back(h.strain);
  const double top = *std::max_element(qs.begin(), qs.end());
  const double e_static = Slope(qe, qs, 0.2 * top, 0.7 * top);

  auto dynamic =
      Parse(Cylinder("kind = \"shpb\"\nspecimen = \"cylinder\"\n", "", 0.05) + kBars + kStriker);
  const Reduced d = RunAndReduce(dynamic);
  const double peak = d.reduced.peak_stress;
  const double e_dynamic = Slope(d.reduced.strain, d.reduced.stress, 0.2 * peak, 0.7 * peak);
  EXPECT_GT(e_static, 1e9);
  EXPECT_NEAR(e_dynamic / e_static, 1.0, 0.05)
      << "dynamic " << e_dynamic << " Pa, quasi-static " << e_static << " Pa";

  // Within 5 % of the true forces on the faces once in equilibrium.
  const FaceCheck faces = AgainstFaces(d, kArea);
  EXPECT_GT(faces.compared, 20);
  EXPECT_LT(faces.worst_back, 0.05);
  EXPECT_LT(faces.worst_front, 0.05);
  std::printf(
      "E dynamic / quasi-static = %.4f (%.4g / %.4g Pa); 1-wave / back face within %.2f %%, 2-wave "
      "/ front face within %.2f %% "
      "over %d samples; peak %.4g Pa, plateau %.4g /s\n",
      e_dynamic / e_static, e_dynamic, e_static, 100 * faces.worst_back, 100 * faces.worst_front,
      faces.compared, peak, d.reduced.plateau.mean);
}

// An aluminium transmitted bar (E 70 GPa, 2,700 kg/m^3: the softer bar a weak rock's signal
// needs) on the same specimen: the scene's bars with their [bars.transmitted] reach the
// reduction whole, so its 1-wave stress, from the transmitted bar's own E A, still reads the true
// back face within 5 %, and the 2-wave the front face (the steel bar's E A).
TEST(VirtualShpb, ATransmittedBarOfItsOwnMaterialReducesToTheFaceForces) {
  const std::string transmitted = "[bars.transmitted]\nyoungs_modulus = 70e9\ndensity = 2700\n";
  const auto c = Parse(Cylinder("kind = \"shpb\"\nspecimen = \"cylinder\"\n", "", 0.05) + kBars +
                       transmitted + kStriker);
  const Reduced d = RunAndReduce(c);
  const FaceCheck faces = AgainstFaces(d, kArea);
  EXPECT_GT(faces.compared, 20);
  EXPECT_LT(faces.worst_back, 0.05);
  EXPECT_LT(faces.worst_front, 0.05);
  std::printf(
      "aluminium transmitted bar: 1-wave / back face within %.2f %%, 2-wave / front face "
      "within %.2f %% over %d samples\n",
      100 * faces.worst_back, 100 * faces.worst_front, faces.compared);
}

}  // namespace
}  // namespace rocklab
