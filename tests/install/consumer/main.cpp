// Uses the installed rocklab: a bar's wave speed against sqrt(E / rho) worked by hand, and a
// DIC config written and read back through the schema. Exit 0 when both hold.
#include <cmath>
#include <cstdio>

#include "core/config.hpp"
#include "core/version.hpp"
#include "dic/config.hpp"
#include "shpb/config.hpp"

int main() {
  rocklab::shpb::BarOptions bar;
  bar.youngs_modulus = 200e9;
  bar.density = 7850;
  const double c0 = std::sqrt(200e9 / 7850.0);  // 5047.54 m/s
  rocklab::dic::DicConfig dic;
  dic.images.folder = "frames";
  dic.images.frame_rate = 1e5;
  dic.roi.radius = 40;
  const auto again = rocklab::core::ParseConfig<rocklab::dic::DicConfig>(
      rocklab::core::ConfigDocument::Parse(rocklab::core::ConfigToToml(dic), "written", "/data"));
  const bool ok = std::abs(bar.WaveSpeed() - c0) < 1e-9 * c0 && again.roi.radius == 40 &&
                  again.images.folder == "/data/frames";
  std::printf("rocklab %s: wave speed %.2f m/s, dic config read back %s\n",
              std::string(rocklab::core::kVersion).c_str(), bar.WaveSpeed(),
              ok ? "whole" : "changed");
  return ok ? 0 : 1;
}
