// Particles as VTK XML unstructured grids (.vtu) for ParaView: one vertex cell per sphere, with
// its radius (for the Glyph filter's scale), velocity, angular velocity, grain id and damage
// (fraction of its bonds lost); a .pvd collection lists the files of a run with their times.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "dem/particles.hpp"

namespace rocklab::dem {

// `fields`: more per-particle scalars by name (e.g. a grain map's mean strengths).
std::string ParticlesVtu(
    const Particles& particles, const std::vector<double>& damage,
    const std::vector<std::pair<std::string, std::vector<double>>>& fields = {});
// (time s, file name relative to the .pvd) per entry.
std::string VtkCollection(const std::vector<std::pair<double, std::string>>& files);

}  // namespace rocklab::dem
