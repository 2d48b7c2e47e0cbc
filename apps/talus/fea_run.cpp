#include "fea_run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "fem/stress.hpp"
#include "geometry/split.hpp"
#include "io/files.hpp"

namespace talus::app {
namespace {

using breakage::ContactLoad;

// The arc [s - w/2, s + w/2] around the boundary point nearest `at`.
std::pair<double, double> arc_around(const fem::BodyModel& m, Vec2 at, double width) {
  const double s = m.boundary().arc_position(at);
  return {s - 0.5 * width, s + 0.5 * width};
}

void build_given(const io::FeaSpec& spec, const fem::BodyModel& m, fem::LoadCase& lc) {
  lc.clear();
  for (const io::FeaLoad& l : spec.loads) {
    const auto [s0, s1] = arc_around(m, l.at, l.width);
    lc.loads.push_back({m.boundary().add_arc_patch(lc, s0, s1), l.force});
  }
  for (const io::FeaFix& f : spec.fixes) {
    std::vector<int> patches;
    const auto [s0, s1] = arc_around(m, f.at, f.width);
    if (f.rigid && f.width > 0.0) {
      // Every boundary node inside the arc is held on its own (a clamped face).
      const double p = m.boundary().perimeter();
      for (int k = 0; k < m.n_boundary(); ++k) {
        const double sk = m.boundary().arc_position(m.mesh().nodes[m.mesh().boundary[k]]);
        const double rel = std::fmod(sk - s0 + 2.0 * p, p);
        if (rel <= s1 - s0 + 1e-12 * p) patches.push_back(m.boundary().add_node_patch(lc, k));
      }
    } else {
      patches.push_back(m.boundary().add_arc_patch(lc, s0, s1));
    }
    for (int pa : patches) {
      if (f.fix_x) lc.constraints.push_back({pa, {1.0, 0.0}});
      if (f.fix_y) lc.constraints.push_back({pa, {0.0, 1.0}});
    }
  }
}

std::vector<ContactLoad> contacts_of(const io::FeaSpec& spec, const fem::BodyModel& m) {
  std::vector<ContactLoad> cs;
  for (const io::FeaLoad& l : spec.loads) {
    const auto [s0, s1] = arc_around(m, l.at, l.width);
    const Vec2 on = m.boundary().point(m.boundary().arc_position(l.at));
    cs.push_back({on, l.force, m.boundary().point(s0), m.boundary().point(s1)});
  }
  return cs;
}

nlohmann::ordered_json vec(Vec2 v) {
  return nlohmann::ordered_json::array({v.x, v.y});
}

// The line clipped to the body: its two crossing points with the outline (empty if it misses).
std::vector<Vec2> line_segment(const io::FeaSpec& spec, const breakage::Line& l) {
  const auto cut = split_by_line(spec.body, l.point, l.direction);
  if (!cut) return {};
  return {cut->cut_a, cut->cut_b};
}

std::string elements_csv(const FeaOutcome& out) {
  const auto& m = *out.model;
  const auto& ws = out.scratch.ws;
  const auto& es = out.scratch.elements;
  std::ostringstream s;
  s << "element,x,y,area_m2,sxx_pa,syy_pa,sxy_pa,sigma1_pa,sigma3_pa,theta1_rad,mode,sf,plastic,weak\n";
  for (int e = 0; e < m.n_elements(); ++e) {
    const fem::Principal p = fem::principal_compression_positive(ws.sxx[e], ws.syy[e], ws.sxy[e]);
    const Vec2 c = m.centroids()[e];
    s << e << ',' << io::format_double(c.x) << ',' << io::format_double(c.y) << ','
      << io::format_double(m.areas()[e]) << ',' << io::format_double(p.sxx) << ',' << io::format_double(p.syy)
      << ',' << io::format_double(p.sxy) << ',' << io::format_double(p.sigma1) << ','
      << io::format_double(p.sigma3) << ',' << io::format_double(p.theta1) << ',' << to_string(es.mode[e])
      << ',' << (std::isinf(es.sf[e]) ? std::string("inf") : io::format_double(es.sf[e])) << ','
      << (es.sf[e] < 1.0 ? 1 : 0) << ',' << (m.strength_factors()[e] < 1.0 ? 1 : 0) << '\n';
  }
  return s.str();
}

void vtu_array(std::ostringstream& s, const char* name, int ncomp, const std::vector<double>& v) {
  s << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"" << ncomp
    << "\" format=\"ascii\">\n         ";
  for (double x : v) s << ' ' << (std::isfinite(x) ? io::format_double(x) : std::string("1e300"));
  s << "\n        </DataArray>\n";
}

std::string mesh_vtu(const io::FeaSpec& spec, const FeaOutcome& out) {
  const auto& m = *out.model;
  const auto& es = out.scratch.elements;
  const auto& d = out.decision;
  std::vector<Vec2> pts = m.mesh().nodes;
  const std::vector<Vec2> seg = d.line ? line_segment(spec, *d.line) : std::vector<Vec2>{};
  const int ne = m.n_elements();
  const int ncell = ne + (seg.empty() ? 0 : 1);
  for (Vec2 p : seg) pts.push_back(p);
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
       "byte_order=\"LittleEndian\">\n"
    << "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"" << pts.size() << "\" NumberOfCells=\"" << ncell
    << "\">\n      <Points>\n";
  std::vector<double> xyz;
  for (Vec2 p : pts) xyz.insert(xyz.end(), {p.x, p.y, 0.0});
  vtu_array(s, "points", 3, xyz);
  s << "      </Points>\n      <Cells>\n        <DataArray type=\"Int64\" Name=\"connectivity\" "
       "format=\"ascii\">\n         ";
  for (const auto& t : m.mesh().elements) s << ' ' << t[0] << ' ' << t[1] << ' ' << t[2];
  if (!seg.empty()) s << ' ' << m.n_nodes() << ' ' << m.n_nodes() + 1;
  s << "\n        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n       "
       "  ";
  for (int e = 0; e < ne; ++e) s << ' ' << 3 * (e + 1);
  if (!seg.empty()) s << ' ' << 3 * ne + 2;
  s << "\n        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n        "
       " ";
  for (int e = 0; e < ne; ++e) s << " 5";  // VTK_TRIANGLE
  if (!seg.empty()) s << " 3";             // VTK_LINE: the breakage line
  s << "\n        </DataArray>\n      </Cells>\n      <CellData Scalars=\"sf\">\n";
  const auto& ws = out.scratch.ws;
  std::vector<double> sf, plastic, weak, mode, kind, s1, s3, stress;
  for (int e = 0; e < ncell; ++e) {
    const bool el = e < ne;
    const fem::Principal p =
        el ? fem::principal_compression_positive(ws.sxx[e], ws.syy[e], ws.sxy[e]) : fem::Principal{};
    sf.push_back(el ? es.sf[e] : -1.0);
    plastic.push_back(el && es.sf[e] < 1.0 ? 1.0 : 0.0);
    weak.push_back(el && m.strength_factors()[e] < 1.0 ? 1.0 : 0.0);
    mode.push_back(el ? static_cast<double>(es.mode[e]) : -1.0);
    kind.push_back(el ? 0.0 : 1.0);
    s1.push_back(p.sigma1);
    s3.push_back(p.sigma3);
    stress.insert(stress.end(), {p.sxx, p.syy, p.sxy});
  }
  vtu_array(s, "sf", 1, sf);
  vtu_array(s, "plastic", 1, plastic);
  vtu_array(s, "weak", 1, weak);
  vtu_array(s, "mode", 1, mode);  // 0 none, 1 tensile, 2 shear
  vtu_array(s, "sigma1_pa", 1, s1);
  vtu_array(s, "sigma3_pa", 1, s3);
  vtu_array(s, "stress_xx_yy_xy_pa", 3, stress);
  vtu_array(s, "breakage_line", 1, kind);
  s << "      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return s.str();
}

}  // namespace

FeaOutcome run_fea(const io::FeaSpec& spec) {
  FeaOutcome out;
  try {
    out.model = std::make_unique<fem::BodyModel>(spec.body, spec.model);
  } catch (const std::invalid_argument& e) {
    throw InputError({spec.file, 0, "body"}, std::string("cannot mesh the body: ") + e.what());
  }
  const fem::BodyModel& m = *out.model;
  if (spec.support == io::FeaSupport::kGiven) {
    build_given(spec, m, out.scratch.load_case);
    const fem::SolveStatus st = m.solve(out.scratch.load_case, out.scratch.ws, fem::SolvePath::kDirect);
    if (st == fem::SolveStatus::kMechanism)
      throw InputError({spec.file, 0, "support"}, "the supports leave the body free to move",
                       "supports that hold both translations and the rotation");
    out.decision = breakage::decide(m, spec.breakage, out.scratch);
    return out;
  }
  breakage::BreakageParams params = spec.breakage;
  params.support = spec.support == io::FeaSupport::kPaper         ? breakage::Support::kPaper
                   : spec.support == io::FeaSupport::kPaperRoller ? breakage::Support::kPaperRoller
                                                                  : breakage::Support::kEquilibrium;
  const auto contacts = contacts_of(spec, m);
  out.decision = breakage::analyse(m, contacts, params, out.scratch);
  if (!out.decision.analysed) throw InputError({spec.file, 0, "load"}, "the loads leave nothing to analyse");
  return out;
}

nlohmann::ordered_json fea_result_json(const io::FeaSpec& spec, const FeaOutcome& out) {
  const auto& d = out.decision;
  nlohmann::ordered_json j;
  j["n_elements"] = d.n_elements;
  j["n_nodes"] = out.model->n_nodes();
  j["n_plastic"] = d.n_plastic;
  j["rat"] = d.rat;
  j["ind"] = d.ind;
  j["breaks"] = d.breaks;
  const auto c = spec.breakage.criterion;
  j["criterion"] = c == breakage::Criterion::kInd ? "ind" : c == breakage::Criterion::kBoth ? "both" : "rat";
  j["rat_f"] = spec.breakage.rat_f;
  j["ind_f"] = spec.breakage.ind_f;
  j["support"] = io::to_string(spec.support);
  j["support_fallback"] = d.support_fallback;
  if (d.line) {
    nlohmann::ordered_json l;
    l["fit"] = breakage::to_string(d.line->kind);
    l["m"] = d.line->m;
    l["b"] = d.line->b;
    l["point"] = vec(d.line->point);
    l["direction"] = vec(d.line->direction);
    l["source"] = d.line_source == breakage::LineSource::kFit ? "fit" : "single_element";
    l["n_crossed"] = d.n_crossed;
    const auto seg = line_segment(spec, *d.line);
    if (!seg.empty()) l["segment"] = {vec(seg[0]), vec(seg[1])};
    j["line"] = l;
  } else {
    j["line"] = nullptr;
  }
  auto first = [&](const breakage::FirstPlastic& f) {
    nlohmann::ordered_json o;
    o["element"] = f.element;
    o["mode"] = to_string(f.mode);
    o["sf"] = std::isfinite(f.sf) ? nlohmann::ordered_json(f.sf) : nlohmann::ordered_json(nullptr);
    o["x"] = f.centroid.x;
    o["y"] = f.centroid.y;
    o["theta1_rad"] = f.theta1;
    o["friction_angle_rad"] = f.friction_angle;
    return o;
  };
  j["first_plastic"] = d.n_plastic > 0 ? first(d.first) : nlohmann::ordered_json(nullptr);
  j["min_sf_element"] = d.first.element >= 0 ? first(d.first) : nlohmann::ordered_json(nullptr);
  j["load_sum_n"] = vec(d.load_sum);
  // What the spec applies, for the figure: each load at the boundary point it acts on, and the given
  // supports (the `paper`, `paper-roller` and `equilibrium` supports are chosen by the analysis from the
  // loads).
  j["loads"] = nlohmann::ordered_json::array();
  for (const io::FeaLoad& l : spec.loads)
    j["loads"].push_back({{"at", vec(out.model->boundary().point(out.model->boundary().arc_position(l.at)))},
                          {"force", vec(l.force)},
                          {"width", l.width}});
  j["supports"] = nlohmann::ordered_json::array();
  for (const io::FeaFix& f : spec.fixes)
    j["supports"].push_back(
        {{"at", vec(out.model->boundary().point(out.model->boundary().arc_position(f.at)))},
         {"fix", f.fix_x && f.fix_y ? "xy"
                 : f.fix_x          ? "x"
                                    : "y"},
         {"width", f.width}});
  double scale = 0.0;
  for (const auto& l : spec.loads) scale += length(l.force);
  j["load_scale_n"] = scale;
  return j;
}

void write_fea_outputs(const io::FeaSpec& spec, const FeaOutcome& out, const std::filesystem::path& dir) {
  io::write_file_atomic(dir / "result.json", fea_result_json(spec, out).dump(2) + "\n");
  io::write_file_atomic(dir / "elements.csv", elements_csv(out));
  io::write_file_atomic(dir / "mesh.vtu", mesh_vtu(spec, out));
}

}  // namespace talus::app
