// The DEM's state as VTK XML unstructured grids (.vtu) for ParaView:
// - particles: one vertex cell per sphere, with its radius (for the Glyph filter's scale),
//   velocity, angular velocity, grain id and damage (fraction of its bonds lost);
// - bonds: one line cell per bond between the spheres' centres, with its state (0 intact,
//   1 broken in tension, 2 in shear), its radius and whether it joins two grains (cement);
// - cracks: one vertex per broken bond at the bond's centre, with the time it broke, its
//   normal, mode and the stress it broke at (threshold on time for the cracks up to a moment);
// and a .pvd collection that lists a series' files with their times.
//
// The arrays are written appended in binary, zlib-compressed in 32 kB blocks (VTK's
// vtkZLibDataCompressor layout with UInt64 headers: per array the block count, the block size,
// the last block's size when partial, each block's compressed size, then the blocks), as
// ParaView itself writes them; or, for reading by eye, as ASCII text.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "dem/bond/bond.hpp"
#include "dem/engine.hpp"
#include "dem/particles.hpp"

namespace rocklab::dem {

enum class VtkEncoding { kBinary, kAscii };

// `fields`: more per-particle scalars by name (e.g. a grain map's mean strengths).
std::string ParticlesVtu(
    const Particles& particles, const std::vector<double>& damage,
    const std::vector<std::pair<std::string, std::vector<double>>>& fields = {},
    VtkEncoding encoding = VtkEncoding::kBinary);
std::string BondsVtu(const Particles& particles, const std::vector<Bond>& bonds,
                     VtkEncoding encoding = VtkEncoding::kBinary);
std::string CracksVtu(const std::vector<BreakEvent>& breaks,
                      VtkEncoding encoding = VtkEncoding::kBinary);
// (time s, file name relative to the .pvd) per entry.
std::string VtkCollection(const std::vector<std::pair<double, std::string>>& files);

}  // namespace rocklab::dem
