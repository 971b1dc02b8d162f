#include "dem/shpb_reduction.hpp"

namespace rocklab::dem {

shpb::ShpbConfig ShpbReduction(const SceneConfig& c, const std::filesystem::path& signals_file) {
  shpb::ShpbConfig r;
  r.bars = c.bars;  // the scene's bars are the reduction's (their lengths stay behind)
  r.gauges.incident_distance = c.bars.incident_gauge;
  r.gauges.transmitted_distance = c.bars.transmitted_gauge;
  r.specimen.diameter = c.specimen.diameter;
  if (c.Disc()) {
    r.specimen.kind = shpb::SpecimenKind::kDisc;
    r.specimen.thickness = c.specimen.thickness;
  } else {
    r.specimen.kind = shpb::SpecimenKind::kCylinder;
    r.specimen.length = c.specimen.length;
  }
  r.signals.file = signals_file;
  r.signals.time_column = "time_s";
  r.signals.incident_column = "incident";
  r.signals.transmitted_column = "transmitted";
  r.signals.units = shpb::SignalUnit::kStrain;
  r.signals.compression_positive = true;
  r.signals.clip_level = 1.0;
  r.analysis.dispersion_correction = false;
  return r;
}

}  // namespace rocklab::dem
