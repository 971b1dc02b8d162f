// What dem/output.cpp and dem/study_output.cpp share: the statistics of summary.json and the
// section the pictures show.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/plot.hpp"
#include "dem/particles.hpp"

namespace rocklab::dem::detail {

// The particles of a section through the specimen (the disc's mid-plane, the cylinder's x-y
// plane through its axis) seen along z, each with `value` and, if given, its mark.
core::ParticleMap Section(const Particles& p, const std::vector<double>& value,
                          const std::vector<std::uint8_t>& marks = {});

// Mean, sample standard deviation, range and count of some values; null for none.
nlohmann::json Stats(const std::vector<double>& v);

}  // namespace rocklab::dem::detail
