// HDF5 datasets with unit attributes, in files that h5py and HDFView open.
//
// Every dataset carries a string attribute "units" (SI spelling, "" for dimensionless) and,
// when given, "description". Intermediate groups are created as needed, large datasets are
// chunked and deflate-compressed. H5Writer writes to a temporary file that Commit renames, so a
// crash never leaves a truncated file under the final name. Layouts per module are in
// docs/formats.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace rocklab::core {

// Element types that datasets may hold.
template <class T>
concept H5Element =
    std::is_same_v<T, double> || std::is_same_v<T, float> || std::is_same_v<T, std::int32_t> ||
    std::is_same_v<T, std::int64_t> || std::is_same_v<T, std::uint8_t> ||
    std::is_same_v<T, std::uint16_t> || std::is_same_v<T, std::uint32_t>;

template <class T>
struct H5Dataset {
  std::vector<T> data;            // row-major
  std::vector<std::size_t> dims;  // e.g. {frames, rows, cols}
  std::string units;              // the "units" attribute; empty when absent
  std::string description;        // the "description" attribute; empty when absent
};

class H5Writer {
 public:
  explicit H5Writer(std::filesystem::path target);
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;
  ~H5Writer();

  // Writes `data` (row-major, product of dims elements) as dataset `path` ("/fields/u_x").
  template <H5Element T>
  void Write(std::string_view path, std::span<const T> data, std::vector<std::size_t> dims,
             std::string_view units, std::string_view description = {});
  // A string or number attribute on a group or dataset ("/" for the file).
  void SetAttribute(std::string_view object_path, std::string_view name, std::string_view value);
  void SetAttribute(std::string_view object_path, std::string_view name, double value);
  // Closes the file and renames it to the target.
  void Commit();

 private:
  void WriteRaw(std::string_view path, const void* data, std::int64_t type,
                const std::vector<std::size_t>& dims, std::string_view units,
                std::string_view description);
  AtomicFile file_;
  std::int64_t handle_ = -1;
};

class H5Reader {
 public:
  explicit H5Reader(const std::filesystem::path& path);
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;
  ~H5Reader();

  bool Exists(std::string_view path) const;
  // Reads a dataset, converting to T; InputError naming the file and path when absent.
  template <H5Element T>
  H5Dataset<T> Read(std::string_view path) const;
  std::optional<std::string> StringAttribute(std::string_view object_path,
                                             std::string_view name) const;
  std::optional<double> NumberAttribute(std::string_view object_path, std::string_view name) const;
  // Names of the members of a group.
  std::vector<std::string> List(std::string_view group) const;

 private:
  std::vector<std::size_t> Dims(std::string_view path) const;
  void ReadRaw(std::string_view path, std::int64_t type, void* buffer) const;
  std::string path_;
  std::int64_t handle_ = -1;
};

// The HDF5 native type id for T (an hid_t), used by the templates above.
template <H5Element T>
std::int64_t H5NativeType();
template <>
std::int64_t H5NativeType<double>();
template <>
std::int64_t H5NativeType<float>();
template <>
std::int64_t H5NativeType<std::int32_t>();
template <>
std::int64_t H5NativeType<std::int64_t>();
template <>
std::int64_t H5NativeType<std::uint8_t>();
template <>
std::int64_t H5NativeType<std::uint16_t>();
template <>
std::int64_t H5NativeType<std::uint32_t>();

template <H5Element T>
void H5Writer::Write(std::string_view path, std::span<const T> data, std::vector<std::size_t> dims,
                     std::string_view units, std::string_view description) {
  std::size_t n = 1;
  for (auto d : dims) n *= d;
  ROCKLAB_CHECK(n == data.size(), "dataset " + std::string(path) + ": dims do not match the data");
  WriteRaw(path, data.data(), H5NativeType<T>(), dims, units, description);
}

template <H5Element T>
H5Dataset<T> H5Reader::Read(std::string_view path) const {
  H5Dataset<T> out;
  out.dims = Dims(path);
  std::size_t n = 1;
  for (auto d : out.dims) n *= d;
  out.data.resize(n);
  ReadRaw(path, H5NativeType<T>(), out.data.data());
  out.units = StringAttribute(path, "units").value_or("");
  out.description = StringAttribute(path, "description").value_or("");
  return out;
}

}  // namespace rocklab::core
