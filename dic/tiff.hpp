// Frame times carried inside a multi-page TIFF, as microscopy and high-speed camera software
// write them.
//
// The first page's ImageDescription (tag 270) of a classic or BigTIFF file is read without
// decoding any pixels. Two layouts carry times:
// - OME-TIFF: an OME-XML document whose <Plane> elements give each time point's DeltaT
//   (attribute TheT, DeltaT and DeltaTUnit: s, ms, us/µs, ns, min; seconds when absent);
// - ImageJ stacks: "ImageJ=..." lines with finterval= (one interval a frame) in tunit=
//   (seconds when absent).
// The pages themselves are decoded by OpenCV (LoadSequenceFile).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "dic/image.hpp"

namespace rocklab::dic {

// Seconds from the first frame for each of `pages` pages, or empty when the file carries no
// times. InputError when the file is not a TIFF, is cut short, or its times are not one per
// page, increasing.
std::vector<double> ReadTiffFrameTimes(const std::filesystem::path& path, std::size_t pages);

// Writes `frames` (8- or 16-bit grey, one size) as an uncompressed little-endian multi-page
// TIFF, `description` (when not empty) as the first page's ImageDescription.
void WriteTiffPages(const std::filesystem::path& path, const std::vector<Image>& frames,
                    const std::string& description);

// Writes `frames` (8- or 16-bit grey, one size) as an uncompressed little-endian multi-page
// TIFF whose first page carries an OME-XML description with each frame's DeltaT in seconds
// (`times`: empty for none): what a camera's export gives, for tests and virtual sequences.
void WriteOmeTiff(const std::filesystem::path& path, const std::vector<Image>& frames,
                  const std::vector<double>& times);

}  // namespace rocklab::dic
