#include "core/hdf5_io.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>

namespace rocklab::core {

static_assert(sizeof(hid_t) == sizeof(std::int64_t),
              "hid_t is expected to be 64-bit (HDF5 >= 1.10)");

namespace {

// Closes an HDF5 identifier with the right function when it goes out of scope.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = -1; }
  Handle& operator=(Handle&&) = delete;
  ~Handle() {
    if (id_ >= 0) closer_(id_);
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  Closer closer_;
};

void SilenceHdf5() {
  static const bool silenced = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)silenced;
}

[[noreturn]] void Fail(const std::string& file, std::string_view what) {
  throw RuntimeFailure(fmt::format("HDF5 {}: {}", file, what));
}

hid_t LinkCreationList() {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  return lcpl;
}

void WriteStringAttribute(hid_t object, std::string_view name, std::string_view value,
                          const std::string& file) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const std::string key(name);
  if (H5Aexists(object, key.c_str()) > 0) H5Adelete(object, key.c_str());
  Handle attr(H5Acreate2(object, key.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  const std::string text(value);
  const char* ptr = text.c_str();
  if (!attr.ok() || H5Awrite(attr.get(), type.get(), &ptr) < 0) {
    Fail(file, fmt::format("cannot write attribute '{}'", name));
  }
}

}  // namespace

template <>
std::int64_t H5NativeType<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
std::int64_t H5NativeType<float>() {
  return H5T_NATIVE_FLOAT;
}
template <>
std::int64_t H5NativeType<std::int32_t>() {
  return H5T_NATIVE_INT32;
}
template <>
std::int64_t H5NativeType<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
std::int64_t H5NativeType<std::uint8_t>() {
  return H5T_NATIVE_UINT8;
}
template <>
std::int64_t H5NativeType<std::uint16_t>() {
  return H5T_NATIVE_UINT16;
}
template <>
std::int64_t H5NativeType<std::uint32_t>() {
  return H5T_NATIVE_UINT32;
}

H5Writer::H5Writer(std::filesystem::path target) : file_(std::move(target)) {
  SilenceHdf5();
  handle_ = H5Fcreate(file_.temp_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (handle_ < 0) Fail(file_.target().string(), "cannot create the file");
}

H5Writer::~H5Writer() {
  if (handle_ >= 0) H5Fclose(handle_);
}

void H5Writer::WriteRaw(std::string_view path, const void* data, std::int64_t type,
                        const std::vector<std::size_t>& dims, std::string_view units,
                        std::string_view description) {
  ROCKLAB_CHECK(handle_ >= 0, "H5Writer used after Commit");
  const std::string name(path);
  std::vector<hsize_t> shape(dims.begin(), dims.end());
  Handle space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  hsize_t total = 1;
  for (auto d : shape) total *= d;
  constexpr hsize_t kChunkElements = 1 << 16;
  if (total > kChunkElements && !shape.empty()) {
    // Chunks of whole trailing rows, about 64 k elements each.
    std::vector<hsize_t> chunk = shape;
    hsize_t inner = 1;
    for (std::size_t i = 1; i < chunk.size(); ++i) inner *= chunk[i];
    chunk[0] = std::clamp<hsize_t>(kChunkElements / std::max<hsize_t>(inner, 1), 1, shape[0]);
    for (std::size_t i = 1; i < chunk.size() && inner > kChunkElements; ++i) {
      inner /= chunk[i];
      chunk[i] = std::max<hsize_t>(
          1, std::min<hsize_t>(chunk[i], kChunkElements / std::max<hsize_t>(inner, 1)));
      inner *= chunk[i];
    }
    H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_deflate(dcpl.get(), 4);
  }
  Handle lcpl(LinkCreationList(), H5Pclose);
  Handle set(
      H5Dcreate2(handle_, name.c_str(), type, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
      H5Dclose);
  if (!set.ok()) Fail(file_.target().string(), fmt::format("cannot create dataset '{}'", name));
  if (total > 0 && H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    Fail(file_.target().string(), fmt::format("cannot write dataset '{}'", name));
  }
  WriteStringAttribute(set.get(), "units", units, file_.target().string());
  if (!description.empty()) {
    WriteStringAttribute(set.get(), "description", description, file_.target().string());
  }
}

void H5Writer::SetAttribute(std::string_view object_path, std::string_view name,
                            std::string_view value) {
  ROCKLAB_CHECK(handle_ >= 0, "H5Writer used after Commit");
  const std::string path(object_path);
  Handle object(H5Oopen(handle_, path.c_str(), H5P_DEFAULT), H5Oclose);
  if (!object.ok()) Fail(file_.target().string(), fmt::format("no object '{}'", path));
  WriteStringAttribute(object.get(), name, value, file_.target().string());
}

void H5Writer::SetAttribute(std::string_view object_path, std::string_view name, double value) {
  ROCKLAB_CHECK(handle_ >= 0, "H5Writer used after Commit");
  const std::string path(object_path);
  const std::string key(name);
  Handle object(H5Oopen(handle_, path.c_str(), H5P_DEFAULT), H5Oclose);
  if (!object.ok()) Fail(file_.target().string(), fmt::format("no object '{}'", path));
  if (H5Aexists(object.get(), key.c_str()) > 0) H5Adelete(object.get(), key.c_str());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(object.get(), key.c_str(), H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT,
                         H5P_DEFAULT),
              H5Aclose);
  if (!attr.ok() || H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0) {
    Fail(file_.target().string(), fmt::format("cannot write attribute '{}'", key));
  }
}

void H5Writer::Commit() {
  ROCKLAB_CHECK(handle_ >= 0, "H5Writer committed twice");
  const herr_t closed = H5Fclose(handle_);
  handle_ = -1;
  if (closed < 0) Fail(file_.target().string(), "cannot close the file");
  file_.Commit();
}

H5Reader::H5Reader(const std::filesystem::path& path) : path_(path.string()) {
  SilenceHdf5();
  if (!std::filesystem::exists(path)) {
    throw InputError(Error{Location{path_, 0, 0, {}}, "no such HDF5 file", "an existing file"});
  }
  handle_ = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (handle_ < 0) {
    throw InputError(Error{Location{path_, 0, 0, {}}, "cannot open as HDF5", "an HDF5 file"});
  }
}

H5Reader::~H5Reader() {
  if (handle_ >= 0) H5Fclose(handle_);
}

bool H5Reader::Exists(std::string_view path) const {
  const std::string name(path);
  if (name == "/") return true;
  // Check each link along the path, as H5Lexists requires.
  std::size_t pos = 0;
  while (true) {
    pos = name.find('/', pos + 1);
    const std::string prefix = name.substr(0, pos);
    if (H5Lexists(handle_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

std::vector<std::size_t> H5Reader::Dims(std::string_view path) const {
  const std::string name(path);
  if (!Exists(name)) {
    throw InputError(Error{Location{path_, 0, 0, name}, fmt::format("no dataset '{}'", name),
                           "an existing dataset"});
  }
  Handle set(H5Dopen2(handle_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.ok()) Fail(path_, fmt::format("'{}' is not a dataset", name));
  Handle space(H5Dget_space(set.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> shape(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr);
  return {shape.begin(), shape.end()};
}

void H5Reader::ReadRaw(std::string_view path, std::int64_t type, void* buffer) const {
  const std::string name(path);
  Handle set(H5Dopen2(handle_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.ok()) Fail(path_, fmt::format("cannot open dataset '{}'", name));
  if (H5Dread(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer) < 0) {
    Fail(path_, fmt::format("cannot read dataset '{}' as the requested type", name));
  }
}

namespace {
// The attribute `name` of the object at `path` and its type; nullopt when either is absent.
std::optional<std::pair<Handle, Handle>> OpenAttribute(hid_t file, const std::string& path,
                                                       const std::string& name) {
  Handle object(H5Oopen(file, path.c_str(), H5P_DEFAULT), H5Oclose);
  if (!object.ok() || H5Aexists(object.get(), name.c_str()) <= 0) return std::nullopt;
  Handle attr(H5Aopen(object.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  std::optional<std::pair<Handle, Handle>> out;
  out.emplace(std::move(attr), std::move(type));
  return out;
}
}  // namespace

std::optional<std::string> H5Reader::StringAttribute(std::string_view object_path,
                                                     std::string_view name) const {
  if (!Exists(object_path)) return std::nullopt;
  const auto opened = OpenAttribute(handle_, std::string(object_path), std::string(name));
  if (!opened) return std::nullopt;
  const hid_t attr = opened->first.get();
  const hid_t file_type = opened->second.get();
  if (H5Tget_class(file_type) != H5T_STRING) return std::nullopt;
  if (H5Tis_variable_str(file_type) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(file_type));
    char* text = nullptr;
    if (H5Aread(attr, mem.get(), &text) < 0 || text == nullptr) return std::nullopt;
    std::string out(text);
    H5free_memory(text);
    return out;
  }
  std::string out(H5Tget_size(file_type), '\0');
  if (H5Aread(attr, file_type, out.data()) < 0) return std::nullopt;
  out.erase(std::find(out.begin(), out.end(), '\0'), out.end());
  return out;
}

std::optional<double> H5Reader::NumberAttribute(std::string_view object_path,
                                                std::string_view name) const {
  if (!Exists(object_path)) return std::nullopt;
  const auto opened = OpenAttribute(handle_, std::string(object_path), std::string(name));
  if (!opened) return std::nullopt;
  const H5T_class_t cls = H5Tget_class(opened->second.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) return std::nullopt;
  double value = 0.0;
  if (H5Aread(opened->first.get(), H5T_NATIVE_DOUBLE, &value) < 0) return std::nullopt;
  return value;
}

std::vector<std::string> H5Reader::List(std::string_view group) const {
  const std::string name(group);
  std::vector<std::string> out;
  Handle g(H5Gopen2(handle_, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.ok()) {
    throw InputError(Error{Location{path_, 0, 0, name}, fmt::format("no group '{}'", name),
                           "an existing group"});
  }
  H5G_info_t info;
  H5Gget_info(g.get(), &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len =
        H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) continue;
    std::string member(static_cast<std::size_t>(len) + 1, '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, member.data(), member.size(),
                       H5P_DEFAULT);
    member.resize(static_cast<std::size_t>(len));
    out.push_back(member);
  }
  return out;
}

}  // namespace rocklab::core
