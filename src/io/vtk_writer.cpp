#include "io/vtk_writer.hpp"

#include <fmt/format.h>

#include <sstream>

#include "analysis/measure.hpp"
#include "io/files.hpp"

namespace talus::io {
namespace {

void header(std::ostringstream& os, std::size_t n_points, std::size_t n_lines, std::size_t n_polys) {
  os << "<?xml version=\"1.0\"?>\n"
     << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
     << "<PolyData>\n"
     << fmt::format(
            "<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
            "NumberOfPolys=\"{}\">\n",
            n_points, n_lines, n_polys);
}

void footer(std::ostringstream& os) {
  os << "</Piece>\n</PolyData>\n</VTKFile>\n";
}

template <class T>
void array(std::ostringstream& os, const char* type, const char* name, int components,
           const std::vector<T>& v) {
  os << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\"" << components
     << "\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < v.size(); ++k) {
    os << (k % 9 ? " " : (k ? "\n" : "")) << fmt::format("{}", v[k]);
  }
  os << "\n</DataArray>\n";
}

void points(std::ostringstream& os, const std::vector<Vec2>& pts) {
  std::vector<double> xyz;
  xyz.reserve(3 * pts.size());
  for (Vec2 p : pts) {
    xyz.push_back(p.x);
    xyz.push_back(p.y);
    xyz.push_back(0.0);
  }
  os << "<Points>\n";
  array(os, "Float64", "Points", 3, xyz);
  os << "</Points>\n";
}

void cells(std::ostringstream& os, const char* tag, const std::vector<std::int64_t>& conn,
           const std::vector<std::int64_t>& offsets) {
  os << "<" << tag << ">\n";
  array(os, "Int64", "connectivity", 1, conn);
  array(os, "Int64", "offsets", 1, offsets);
  os << "</" << tag << ">\n";
}

}  // namespace

std::string particles_vtp(const dem::World& w) {
  const dem::Particles& p = w.particles();
  std::vector<std::int64_t> conn;
  std::vector<std::int64_t> offsets;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    for (std::uint32_t k = 0; k < p.count[i]; ++k) conn.push_back(p.offset[i] + k);
    offsets.push_back(static_cast<std::int64_t>(conn.size()));
  }
  std::vector<std::int64_t> id(p.id.begin(), p.id.end());
  std::vector<std::int64_t> generation(p.generation.begin(), p.generation.end());
  std::vector<std::int64_t> broken;
  std::vector<std::int64_t> boundary;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    broken.push_back(p.generation[i] > 0 ? 1 : 0);
    boundary.push_back(p.motion[i] == dem::Motion::kKinematic ? 1 : 0);
  }
  std::vector<double> stress;
  std::vector<double> mean_stress;
  for (const analysis::Stress2& s : analysis::particle_stresses(w)) {
    stress.insert(stress.end(), {s.xx, s.yy, s.xy});
    mean_stress.push_back(0.5 * (s.xx + s.yy));
  }
  std::ostringstream os;
  header(os, p.world_vertices.size(), 0, p.size_n());
  points(os, p.world_vertices);
  cells(os, "Polys", conn, offsets);
  os << "<CellData Scalars=\"generation\">\n";
  array(os, "Int64", "id", 1, id);
  array(os, "Int64", "generation", 1, generation);
  array(os, "Int64", "broken", 1, broken);
  array(os, "Int64", "boundary", 1, boundary);
  array(os, "Float64", "stress", 3, stress);  // sxx, syy, sxy in Pa, compression positive
  array(os, "Float64", "mean_stress", 1, mean_stress);
  os << "</CellData>\n";
  footer(os);
  return os.str();
}

std::string contacts_vtp(const dem::World& w) {
  const dem::Particles& p = w.particles();
  std::vector<Vec2> pts;
  std::vector<std::int64_t> conn;
  std::vector<std::int64_t> offsets;
  std::vector<double> fn;
  std::vector<double> ft;
  std::vector<std::int64_t> kind;  // 0 particle-particle, 1 particle-wall (or membrane), 2 membrane segment
  auto line = [&](Vec2 a, Vec2 b, double n, double t, int k) {
    conn.push_back(static_cast<std::int64_t>(pts.size()));
    pts.push_back(a);
    conn.push_back(static_cast<std::int64_t>(pts.size()));
    pts.push_back(b);
    offsets.push_back(static_cast<std::int64_t>(conn.size()));
    fn.push_back(n);
    ft.push_back(t);
    kind.push_back(k);
  };
  for (const dem::Contact& c : w.contacts()) line(p.position[c.i], p.position[c.j], c.fn, length(c.ft), 0);
  for (const dem::WallContact& c : w.wall_contacts())
    line(p.position[c.i], c.geom.point, c.fn, length(c.ft), 1);
  // The membrane's segments, with their axial (spring) force as the normal force.
  if (const dem::Membrane* m = w.membrane()) {
    for (std::size_t k = 0; k < dem::node_count(*m); ++k) {
      if (dem::is_segment(*m, k))
        line(m->position[k], m->position[k + 1], dem::axial_force(*m, k, w.params().thickness), 0.0, 2);
    }
  }
  std::ostringstream os;
  header(os, pts.size(), offsets.size(), 0);
  points(os, pts);
  cells(os, "Lines", conn, offsets);
  os << "<CellData Scalars=\"normal_force_n\">\n";
  array(os, "Float64", "normal_force_n", 1, fn);
  array(os, "Float64", "tangential_force_n", 1, ft);
  array(os, "Int64", "wall_contact", 1, kind);
  os << "</CellData>\n";
  footer(os);
  return os.str();
}

VtkSeries::VtkSeries(std::filesystem::path dir) : dir_(std::move(dir)) {
  std::filesystem::create_directories(dir_);
}

std::vector<double> VtkSeries::times() const {
  std::vector<double> t;
  for (const Entry& e : entries_) t.push_back(e.time);
  return t;
}

namespace {
std::string stamp(std::size_t k) {
  return fmt::format("{:06d}", k);
}
}  // namespace

void VtkSeries::restore(const std::vector<double>& times) {
  entries_.clear();
  for (std::size_t k = 0; k < times.size(); ++k)
    entries_.push_back({times[k], "particles_" + stamp(k) + ".vtp", "contacts_" + stamp(k) + ".vtp"});
}

void VtkSeries::write(const dem::World& w) {
  const std::size_t k = entries_.size();
  Entry e{w.time(), "particles_" + stamp(k) + ".vtp", "contacts_" + stamp(k) + ".vtp"};
  write_file_atomic(dir_ / e.particles, particles_vtp(w));
  write_file_atomic(dir_ / e.contacts, contacts_vtp(w));
  entries_.push_back(e);
  std::ostringstream os;
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const Entry& x : entries_) {
    os << fmt::format("<DataSet timestep=\"{}\" part=\"0\" file=\"{}\"/>\n", x.time, x.particles);
    os << fmt::format("<DataSet timestep=\"{}\" part=\"1\" file=\"{}\"/>\n", x.time, x.contacts);
  }
  os << "</Collection>\n</VTKFile>\n";
  write_file_atomic(dir_ / "series.pvd", os.str());
}

}  // namespace talus::io
