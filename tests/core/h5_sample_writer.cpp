// Writes a small HDF5 file with core::H5Writer for h5py_check.py to open.
#include <iostream>
#include <vector>

#include "core/hdf5_io.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: h5_sample_writer OUT.h5\n";
    return 2;
  }
  rocklab::core::H5Writer w(argv[1]);
  const std::vector<double> u = {0.0, 0.25, 0.5, 0.75, 1.0, 1.25};
  w.Write<double>("/fields/u_x", u, {2, 3}, "m", "horizontal displacement");
  const std::vector<std::uint16_t> frame = {0, 4095, 65535, 7};
  w.Write<std::uint16_t>("/frames/f0", frame, {2, 2}, "counts");
  w.SetAttribute("/", "rocklab_version", "test");
  w.SetAttribute("/fields", "frame_rate", 663000.0);
  w.Commit();
  return 0;
}
