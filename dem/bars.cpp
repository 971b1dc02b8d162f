#include "dem/bars.hpp"

#include <algorithm>
#include <cmath>

namespace rocklab::dem {

BarOptions::BarOptions() {
  youngs_modulus = 200e9;
  density = 7850.0;
  diameter = 0.025;
}

void BarOptions::Describe(core::Schema<BarOptions>& s) {
  s.Field("youngs_modulus", &BarOptions::youngs_modulus, "Young's modulus of the bars")
      .Unit("Pa")
      .Above(0);
  s.Field("density", &BarOptions::density, "density of the bars").Unit("kg/m^3").Above(0);
  s.Field("diameter", &BarOptions::diameter, "bar diameter").Unit("m").Above(0);
  DescribeBeyondMaterial(s);
  s.Field("incident_length", &BarOptions::incident_length, "length of the incident bar")
      .Unit("m")
      .Above(0);
  s.Field("transmitted_length", &BarOptions::transmitted_length, "length of the transmitted bar")
      .Unit("m")
      .Above(0);
  s.Field("incident_gauge", &BarOptions::incident_gauge,
          "incident gauge's distance from the specimen face")
      .Unit("m")
      .Above(0);
  s.Field("transmitted_gauge", &BarOptions::transmitted_gauge,
          "transmitted gauge's distance from the specimen face")
      .Unit("m")
      .Above(0);
}

void RecorderOptions::Describe(core::Schema<RecorderOptions>& s) {
  s.Field("sample_rate", &RecorderOptions::sample_rate, "samples per second of the gauge record")
      .Unit("Hz")
      .Above(0);
  s.Field("pre_trigger", &RecorderOptions::pre_trigger,
          "record before the incident front reaches its gauge")
      .Unit("s")
      .Min(0);
  s.Field("duration", &RecorderOptions::duration,
          "whole record; 0: until the reflected and transmitted pulses have passed")
      .Unit("s")
      .Min(0);
}

SplitBar::SplitBar(const BarOptions& bars, const StrikerOptions& striker, double dt)
    : bars_(bars),
      pulse_(striker, bars.Incident().WaveSpeed()),
      dt_(dt),
      c1_(bars.Incident().WaveSpeed()),
      ea1_(bars.Incident().AxialStiffness()),
      c2_(bars.Transmitted().WaveSpeed()),
      ea2_(bars.Transmitted().AxialStiffness()) {}

double SplitBar::At(const std::vector<double>& h, double t) const {
  if (t <= 0 || h.empty()) return 0.0;
  const double x = t / dt_;
  const auto i = static_cast<std::size_t>(x);
  if (i + 1 >= h.size()) return h.back();
  const double f = x - static_cast<double>(i);
  return (1.0 - f) * h[i] + f * h[i + 1];
}

double SplitBar::IncidentAtFace(double t) const {
  return pulse_(t) - ReflectedAtFace(t - 2.0 * bars_.incident_length / c1_);
}

double SplitBar::ReflectedAtFace(double t) const {
  if (t <= 0) return 0.0;
  const double end = static_cast<double>(g1_.size() - (g1_.empty() ? 0 : 1)) * dt_;
  if (t > end) return -IncidentAtFace(t);  // the free face of a specimen that carries nothing
  return At(g1_, t);
}

double SplitBar::TransmittedAtFace(double t) const {
  if (t <= 0) return 0.0;
  const double end = static_cast<double>(f2_.size() - (f2_.empty() ? 0 : 1)) * dt_;
  if (t > end) return -TransmittedBack(t);
  return At(f2_, t);
}

double SplitBar::TransmittedBack(double t) const {
  return -TransmittedAtFace(t - 2.0 * bars_.transmitted_length / c2_);
}

void SplitBar::Step(double front_force, double back_force) {
  const double t = time();
  const double f1 = IncidentAtFace(t);
  const double g1 = front_force / ea1_ - f1;
  const double g2 = TransmittedBack(t);
  const double f2 = back_force / ea2_ - g2;
  g1_.push_back(g1);
  f2_.push_back(f2);
  v1_ = c1_ * (f1 - g1);
  v2_ = c2_ * (f2 - g2);
}

BarSignals SplitBar::Gauges(const RecorderOptions& recorder) const {
  const double d1 = bars_.incident_gauge, d2 = bars_.transmitted_gauge;
  const double duration = recorder.duration > 0 ? recorder.duration
                                                : recorder.pre_trigger + 1.2 * pulse_.duration() +
                                                      2.0 * std::max(d1 / c1_, d2 / c2_);
  const auto n = static_cast<std::size_t>(std::ceil(duration * recorder.sample_rate));
  BarSignals s;
  s.time.resize(n);
  s.incident.resize(n);
  s.transmitted.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double tr = -recorder.pre_trigger + static_cast<double>(k) / recorder.sample_rate;
    const double tf = tr - d1 / c1_;  // the face clock
    s.time[k] = tr;
    s.incident[k] = IncidentAtFace(tf + d1 / c1_) + ReflectedAtFace(tf - d1 / c1_);
    s.transmitted[k] = TransmittedAtFace(tf - d2 / c2_) + TransmittedBack(tf + d2 / c2_);
  }
  return s;
}

}  // namespace rocklab::dem
