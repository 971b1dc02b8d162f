// Little-endian byte layouts that dic's file writers build in memory (cine, TIFF).
#pragma once

#include <cstddef>
#include <cstring>
#include <string>

namespace rocklab::dic {

// Writes v's bytes at `at`, growing `b` with zeros as needed (this machine is little-endian,
// as both formats written here are).
template <class T>
void PutAt(std::string& b, std::size_t at, T v) {
  if (b.size() < at + sizeof(T)) b.resize(at + sizeof(T), '\0');
  std::memcpy(b.data() + at, &v, sizeof(T));
}

}  // namespace rocklab::dic
