#include "io/vtk_writer.hpp"

#include <fmt/format.h>

#include <sstream>

#include "analysis/measure.hpp"
#include "io/files.hpp"
#include "io/vtk_xml.hpp"

namespace talus::io {
namespace {

std::string piece(std::size_t n_points, std::size_t n_lines, std::size_t n_polys) {
  return fmt::format(
      "<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
      "NumberOfPolys=\"{}\">\n",
      n_points, n_lines, n_polys);
}

// The step, simulation time and (in the loading stage) axial strain of the snapshot, as field data a
// ParaView user sees in the spreadsheet view of any one file.
void field_data(VtkXmlFile& f, const dem::World& w, const SnapshotInfo& info) {
  f.text("<FieldData>\n");
  f.field("step", std::vector<std::int64_t>{w.step_count()});
  f.field("time_s", std::vector<double>{w.time()});
  if (info.loading) f.field("axial_strain", std::vector<double>{info.axial_strain});
  f.text("</FieldData>\n");
}

void points(VtkXmlFile& f, const std::vector<Vec2>& pts) {
  std::vector<double> xyz;
  xyz.reserve(3 * pts.size());
  for (Vec2 p : pts) xyz.insert(xyz.end(), {p.x, p.y, 0.0});
  f.text("<Points>\n");
  f.array("Points", 3, xyz);
  f.text("</Points>\n");
}

void cells(VtkXmlFile& f, const char* tag, const std::vector<std::int64_t>& conn,
           const std::vector<std::int64_t>& offsets) {
  f.text(fmt::format("<{}>\n", tag));
  f.array("connectivity", 1, conn);
  f.array("offsets", 1, offsets);
  f.text(fmt::format("</{}>\n", tag));
}

// A 2D vector field as VTK's 3-component vectors (z = 0), so ParaView can draw it with glyphs.
std::vector<double> vectors(const std::vector<Vec2>& v) {
  std::vector<double> xyz;
  xyz.reserve(3 * v.size());
  for (Vec2 a : v) xyz.insert(xyz.end(), {a.x, a.y, 0.0});
  return xyz;
}

}  // namespace

std::string particles_file(std::size_t k) {
  return fmt::format("particles_{:06d}.vtp", k);
}
std::string contacts_file(std::size_t k) {
  return fmt::format("contacts_{:06d}.vtp", k);
}

std::string particles_vtp(const dem::World& w, const SnapshotInfo& info,
                          const analysis::ParticleMotion* motion) {
  const dem::Particles& p = w.particles();
  const std::size_t n = p.size_n();
  std::vector<std::int64_t> conn;
  std::vector<std::int64_t> offsets;
  std::vector<std::int64_t> broken;
  std::vector<std::int64_t> boundary;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = 0; k < p.count[i]; ++k) conn.push_back(p.offset[i] + k);
    offsets.push_back(static_cast<std::int64_t>(conn.size()));
    broken.push_back(p.generation[i] > 0 ? 1 : 0);
    boundary.push_back(dem::is_boundary(p.motion[i]) ? 1 : 0);
  }
  std::vector<double> stress;
  std::vector<double> mean_stress;
  for (const analysis::Stress2& s : analysis::particle_stresses(w)) {
    stress.insert(stress.end(), {s.xx, s.yy, s.xy});
    mean_stress.push_back(0.5 * (s.xx + s.yy));
  }
  const analysis::ParticleMotion none{std::vector<Vec2>(n), std::vector<double>(n, 0.0)};
  const analysis::ParticleMotion& m = motion ? *motion : none;
  VtkXmlFile f("PolyData");
  field_data(f, w, info);
  f.text(piece(p.world_vertices.size(), 0, n));
  points(f, p.world_vertices);
  cells(f, "Polys", conn, offsets);
  f.text("<CellData Scalars=\"generation\" Vectors=\"displacement\">\n");
  f.array("id", 1, p.id);
  f.array("generation", 1, std::vector<std::int64_t>(p.generation.begin(), p.generation.end()));
  f.array("broken", 1, broken);
  f.array("boundary", 1, boundary);
  f.array("stress", 3, stress);  // sxx, syy, sxy in Pa, compression positive
  f.array("mean_stress", 1, mean_stress);
  f.array("velocity", 3, vectors(p.velocity));          // m/s
  f.array("displacement", 3, vectors(m.displacement));  // m, since the start of the loading stage
  f.array("rotation", 1, m.rotation);                   // rad, counter-clockwise, since then
  f.text("</CellData>\n</Piece>\n");
  return f.finish();
}

std::string contacts_vtp(const dem::World& w, const SnapshotInfo& info) {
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
  VtkXmlFile f("PolyData");
  field_data(f, w, info);
  f.text(piece(pts.size(), offsets.size(), 0));
  points(f, pts);
  cells(f, "Lines", conn, offsets);
  f.text("<CellData Scalars=\"normal_force_n\">\n");
  f.array("normal_force_n", 1, fn);
  f.array("tangential_force_n", 1, ft);
  f.array("wall_contact", 1, kind);
  f.text("</CellData>\n</Piece>\n");
  return f.finish();
}

VtkSeries::VtkSeries(std::filesystem::path dir) : dir_(std::move(dir)) {
  std::filesystem::create_directories(dir_);
}

void VtkSeries::restore(const std::vector<SnapshotRecord>& records) {
  records_ = records;
}

void VtkSeries::write(const dem::World& w, const SnapshotInfo& info, const analysis::ParticleMotion* motion) {
  const std::size_t k = records_.size();
  write_file_atomic(dir_ / particles_file(k), particles_vtp(w, info, motion));
  write_file_atomic(dir_ / contacts_file(k), contacts_vtp(w, info));
  records_.push_back({w.step_count(), w.time(), info});
  write_index();
}

// series.pvd over every snapshot (time value: the snapshot's number), series_STAGE.pvd over those of the
// loading stage (time value: the axial strain, which grows monotonically while the sample shortens), and
// snapshots.csv.
void VtkSeries::write_index() const {
  const char* head = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  const char* tail = "</Collection>\n</VTKFile>\n";
  auto datasets = [](const std::string& time, std::size_t k) {
    return fmt::format("<DataSet timestep=\"{}\" part=\"0\" file=\"{}\"/>\n", time, particles_file(k)) +
           fmt::format("<DataSet timestep=\"{}\" part=\"1\" file=\"{}\"/>\n", time, contacts_file(k));
  };
  std::string all = head;
  std::string loading = head;
  std::string loading_stage;
  std::ostringstream csv;
  csv << "snapshot,step,time_s,stage,axial_strain,particles_file,contacts_file\n";
  for (std::size_t k = 0; k < records_.size(); ++k) {
    const SnapshotRecord& r = records_[k];
    all += datasets(std::to_string(k), k);
    if (r.info.loading) {
      loading += datasets(format_double(r.info.axial_strain), k);
      loading_stage = r.info.stage;
    }
    csv << k << ',' << r.step << ',' << format_double(r.time_s) << ',' << r.info.stage << ','
        << (r.info.loading ? format_double(r.info.axial_strain) : "") << ',' << particles_file(k) << ','
        << contacts_file(k) << '\n';
  }
  write_file_atomic(dir_ / "series.pvd", all + tail);
  if (!loading_stage.empty()) write_file_atomic(dir_ / ("series_" + loading_stage + ".pvd"), loading + tail);
  write_file_atomic(dir_ / "snapshots.csv", csv.str());
}

}  // namespace talus::io
