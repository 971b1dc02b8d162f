#include "dem/vtk.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "core/error.hpp"

namespace rocklab::dem {

namespace {

static_assert(std::endian::native == std::endian::little, "the VTK files say LittleEndian");

constexpr std::size_t kBlock = 32768;  // bytes of a compressed block before compression

template <class T>
constexpr const char* VtkType() {
  if constexpr (std::is_same_v<T, double>) return "Float64";
  if constexpr (std::is_same_v<T, float>) return "Float32";
  if constexpr (std::is_same_v<T, std::int32_t>) return "Int32";
  if constexpr (std::is_same_v<T, std::int64_t>) return "Int64";
  return "UInt8";
}

// One .vtu file: the XML as it is written, and the appended arrays' bytes.
class VtuWriter {
 public:
  VtuWriter(VtkEncoding encoding, std::size_t points, std::size_t cells) : encoding_(encoding) {
    xml_ = encoding == VtkEncoding::kBinary
               ? "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                 "byte_order=\"LittleEndian\" header_type=\"UInt64\" "
                 "compressor=\"vtkZLibDataCompressor\">\n"
               : "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
                 "byte_order=\"LittleEndian\">\n";
    xml_ += fmt::format("<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
                        points, cells);
  }
  void Open(std::string_view tag) { xml_ += fmt::format("<{}>\n", tag); }
  void Close(std::string_view tag) { xml_ += fmt::format("</{}>\n", tag); }

  template <class T>
  void Array(std::string_view name, const std::vector<T>& v, int components = 1) {
    const std::string head =
        fmt::format("<DataArray type=\"{}\" Name=\"{}\"{}", VtkType<T>(), name,
                    components > 1 ? fmt::format(" NumberOfComponents=\"{}\"", components) : "");
    if (encoding_ == VtkEncoding::kAscii) {
      xml_ += head + " format=\"ascii\">\n";
      for (const T& x : v) {
        if constexpr (std::is_floating_point_v<T>)
          xml_ += fmt::format("{:.9g}\n", x);
        else
          xml_ += fmt::format("{}\n", static_cast<std::int64_t>(x));
      }
      xml_ += "</DataArray>\n";
      return;
    }
    xml_ += head + fmt::format(" format=\"appended\" offset=\"{}\"/>\n", appended_.size());
    Compress(reinterpret_cast<const unsigned char*>(v.data()), v.size() * sizeof(T));
  }

  std::string Finish() {
    xml_ += "</Piece>\n</UnstructuredGrid>\n";
    if (encoding_ == VtkEncoding::kBinary)
      xml_ += "<AppendedData encoding=\"raw\">\n_" + appended_ + "\n</AppendedData>\n";
    xml_ += "</VTKFile>\n";
    return std::move(xml_);
  }

 private:
  // The header (block count, block size, last partial block's size or 0, each block's
  // compressed size) and the blocks.
  void Compress(const unsigned char* data, std::size_t bytes) {
    const std::size_t blocks = (bytes + kBlock - 1) / kBlock;
    std::vector<std::uint64_t> header = {blocks, kBlock, bytes % kBlock};
    std::string body;
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t size = std::min(kBlock, bytes - b * kBlock);
      uLongf packed = compressBound(static_cast<uLong>(size));
      std::string block(packed, '\0');
      const int rc = compress2(reinterpret_cast<Bytef*>(block.data()), &packed, data + b * kBlock,
                               static_cast<uLong>(size), Z_DEFAULT_COMPRESSION);
      ROCKLAB_CHECK(rc == Z_OK, "zlib could not compress a VTK block");
      header.push_back(packed);
      body.append(block.data(), packed);
    }
    appended_.append(reinterpret_cast<const char*>(header.data()),
                     header.size() * sizeof(std::uint64_t));
    appended_ += body;
  }

  VtkEncoding encoding_;
  std::string xml_, appended_;
};

std::vector<double> Flat(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3& x : v) out.insert(out.end(), {x.x, x.y, x.z});
  return out;
}

std::vector<std::int64_t> Count(std::size_t n, std::int64_t from, std::int64_t step) {
  std::vector<std::int64_t> out(n);
  for (std::size_t k = 0; k < n; ++k) out[k] = from + step * static_cast<std::int64_t>(k);
  return out;
}

// One vertex cell a point.
void VertexCells(VtuWriter& w, std::size_t n) {
  w.Open("Cells");
  w.Array("connectivity", Count(n, 0, 1));
  w.Array("offsets", Count(n, 1, 1));
  w.Array("types", std::vector<std::uint8_t>(n, 1));  // VTK_VERTEX
  w.Close("Cells");
}

std::uint8_t ModeCode(BreakMode m) {
  return m == BreakMode::kTension ? 1 : m == BreakMode::kShear ? 2 : 0;
}

}  // namespace

std::string ParticlesVtu(const Particles& p, const std::vector<double>& damage,
                         const std::vector<std::pair<std::string, std::vector<double>>>& fields,
                         VtkEncoding encoding) {
  const std::size_t n = p.size();
  ROCKLAB_CHECK(damage.size() == n, "damage array does not match the particles");
  for (const auto& f : fields)
    ROCKLAB_CHECK(f.second.size() == n, "a particle field does not match the particles");
  VtuWriter w(encoding, n, n);
  w.Open("PointData Scalars=\"damage\" Vectors=\"velocity\"");
  w.Array("radius", p.radius);
  w.Array("velocity", Flat(p.velocity), 3);
  w.Array("angular_velocity", Flat(p.angular_velocity), 3);
  w.Array("grain", p.grain);
  w.Array("damage", damage);
  for (const auto& [name, values] : fields) w.Array(name, values);
  w.Close("PointData");
  w.Open("Points");
  w.Array("position", Flat(p.position), 3);
  w.Close("Points");
  VertexCells(w, n);
  return w.Finish();
}

std::string BondsVtu(const Particles& p, const std::vector<Bond>& bonds, VtkEncoding encoding) {
  const std::size_t n = bonds.size();
  std::vector<std::int64_t> ends;
  std::vector<std::uint8_t> state;
  std::vector<double> radius;
  std::vector<std::uint8_t> cement;
  ends.reserve(2 * n);
  for (const Bond& b : bonds) {
    ROCKLAB_CHECK(b.i < p.size() && b.j < p.size(), "a bond names a particle that is not there");
    ends.insert(ends.end(), {std::int64_t{b.i}, std::int64_t{b.j}});
    state.push_back(ModeCode(b.broken));
    radius.push_back(b.radius);
    cement.push_back(p.grain[b.i] != p.grain[b.j] ? 1 : 0);
  }
  VtuWriter w(encoding, p.size(), n);
  w.Open("CellData Scalars=\"state\"");
  w.Array("state", state);
  w.Array("radius", radius);
  w.Array("cement", cement);
  w.Close("CellData");
  w.Open("Points");
  w.Array("position", Flat(p.position), 3);
  w.Close("Points");
  w.Open("Cells");
  w.Array("connectivity", ends);
  w.Array("offsets", Count(n, 2, 2));
  w.Array("types", std::vector<std::uint8_t>(n, 3));  // VTK_LINE
  w.Close("Cells");
  return w.Finish();
}

std::string CracksVtu(const std::vector<BreakEvent>& breaks, VtkEncoding encoding) {
  const std::size_t n = breaks.size();
  std::vector<Vec3> at, normal;
  std::vector<double> time, stress;
  std::vector<std::uint8_t> mode;
  for (const BreakEvent& e : breaks) {
    at.push_back(e.position), normal.push_back(e.normal), time.push_back(e.time);
    stress.push_back(e.stress), mode.push_back(ModeCode(e.mode));
  }
  VtuWriter w(encoding, n, n);
  w.Open("PointData Scalars=\"time\" Normals=\"normal\"");
  w.Array("time", time);
  w.Array("normal", Flat(normal), 3);
  w.Array("mode", mode);
  w.Array("stress_at_break", stress);
  w.Close("PointData");
  w.Open("Points");
  w.Array("position", Flat(at), 3);
  w.Close("Points");
  VertexCells(w, n);
  return w.Finish();
}

std::string VtkCollection(const std::vector<std::pair<double, std::string>>& files) {
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [time, file] : files)
    out += fmt::format("<DataSet timestep=\"{:.9g}\" file=\"{}\"/>\n", time, file);
  out += "</Collection>\n</VTKFile>\n";
  return out;
}

}  // namespace rocklab::dem
