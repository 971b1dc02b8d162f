#include "dem/vtk.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace rocklab::dem {

namespace {

void Scalars(std::string& out, const char* type, const char* name, std::size_t n, auto value) {
  out += fmt::format("<DataArray type=\"{}\" Name=\"{}\" format=\"ascii\">\n", type, name);
  for (std::size_t k = 0; k < n; ++k) out += fmt::format("{}\n", value(k));
  out += "</DataArray>\n";
}

void Vectors(std::string& out, const char* name, const std::vector<Vec3>& v) {
  out += fmt::format(
      "<DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"3\" format=\"ascii\">\n", name);
  for (const Vec3& x : v) out += fmt::format("{:.9g} {:.9g} {:.9g}\n", x.x, x.y, x.z);
  out += "</DataArray>\n";
}

}  // namespace

std::string ParticlesVtu(const Particles& p, const std::vector<double>& damage,
                         const std::vector<std::pair<std::string, std::vector<double>>>& fields) {
  const std::size_t n = p.size();
  ROCKLAB_CHECK(damage.size() == n, "damage array does not match the particles");
  for (const auto& f : fields)
    ROCKLAB_CHECK(f.second.size() == n, "a particle field does not match the particles");
  std::string out;
  out.reserve(200 * n + 1024);
  out +=
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
      "byte_order=\"LittleEndian\">\n";
  out +=
      fmt::format("<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  out += "<PointData Scalars=\"damage\" Vectors=\"velocity\">\n";
  Scalars(out, "Float64", "radius", n,
          [&](std::size_t k) { return fmt::format("{:.9g}", p.radius[k]); });
  Vectors(out, "velocity", p.velocity);
  Vectors(out, "angular_velocity", p.angular_velocity);
  Scalars(out, "Int32", "grain", n, [&](std::size_t k) { return p.grain[k]; });
  Scalars(out, "Float64", "damage", n,
          [&](std::size_t k) { return fmt::format("{:.6g}", damage[k]); });
  for (const auto& field : fields) {
    const auto& values = field.second;
    Scalars(out, "Float64", field.first.c_str(), n,
            [&values](std::size_t k) { return fmt::format("{:.9g}", values[k]); });
  }
  out += "</PointData>\n<Points>\n";
  Vectors(out, "position", p.position);
  out += "</Points>\n<Cells>\n";
  Scalars(out, "Int64", "connectivity", n, [](std::size_t k) { return k; });
  Scalars(out, "Int64", "offsets", n, [](std::size_t k) { return k + 1; });
  Scalars(out, "UInt8", "types", n, [](std::size_t) { return 1; });  // VTK_VERTEX
  out += "</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return out;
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
