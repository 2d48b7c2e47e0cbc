#include "io/checkpoint.hpp"

#include <fstream>
#include <optional>
#include <sstream>

#include "io/binary.hpp"
#include "io/files.hpp"

namespace talus::io {
namespace {

constexpr char kMagic[8] = {'T', 'A', 'L', 'U', 'S', 'C', 'K', 'P'};
constexpr std::uint32_t kVersion = 4;  // 2: ring anchors, 3: motion references, 4: the membrane

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

void put_particles(BinaryWriter& w, const dem::Particles& p) {
  w.put_vector(p.id);
  w.put_vector(p.parent_id);
  w.put_vector(p.generation);
  w.put_vector(p.origin_id);
  w.put_vector(p.motion);
  w.put_vector(p.position);
  w.put_vector(p.angle);
  w.put_vector(p.velocity);
  w.put_vector(p.anchor);
  w.put_vector(p.omega);
  w.put_vector(p.force);
  w.put_vector(p.torque);
  w.put_vector(p.mass);
  w.put_vector(p.inertia);
  w.put_vector(p.area);
  w.put_vector(p.size);
  w.put_vector(p.radius);
  w.put_vector(p.offset);
  w.put_vector(p.count);
  w.put_vector(p.local_vertices);
  w.put_vector(p.world_vertices);
}

dem::Particles get_particles(BinaryReader& r) {
  dem::Particles p;
  p.id = r.get_vector<std::int64_t>();
  p.parent_id = r.get_vector<std::int64_t>();
  p.generation = r.get_vector<int>();
  p.origin_id = r.get_vector<std::int64_t>();
  p.motion = r.get_vector<dem::Motion>();
  p.position = r.get_vector<Vec2>();
  p.angle = r.get_vector<double>();
  p.velocity = r.get_vector<Vec2>();
  p.anchor = r.get_vector<Vec2>();
  p.omega = r.get_vector<double>();
  p.force = r.get_vector<Vec2>();
  p.torque = r.get_vector<double>();
  p.mass = r.get_vector<double>();
  p.inertia = r.get_vector<double>();
  p.area = r.get_vector<double>();
  p.size = r.get_vector<double>();
  p.radius = r.get_vector<double>();
  p.offset = r.get_vector<std::uint32_t>();
  p.count = r.get_vector<std::uint32_t>();
  p.local_vertices = r.get_vector<Vec2>();
  p.world_vertices = r.get_vector<Vec2>();
  return p;
}

// A flag, then the membrane if there is one.
void put_membrane(BinaryWriter& w, const std::optional<dem::Membrane>& m) {
  w.put(m.has_value());
  if (!m) return;
  w.put_vector(m->position);
  w.put_vector(m->velocity);
  w.put_vector(m->force);
  w.put_vector(m->rest_length);
  w.put(m->n_right);
  w.put(m->pressure);
  w.put(m->modulus);
  w.put(m->damping);
  w.put(m->node_mass);
  w.put(m->bottom_wall);
  w.put(m->top_wall);
}

std::optional<dem::Membrane> get_membrane(BinaryReader& r, const std::string& what) {
  if (!r.get<bool>()) return std::nullopt;
  dem::Membrane m;
  m.position = r.get_vector<Vec2>();
  m.velocity = r.get_vector<Vec2>();
  m.force = r.get_vector<Vec2>();
  m.rest_length = r.get_vector<double>();
  m.n_right = r.get<std::uint32_t>();
  m.pressure = r.get<double>();
  m.modulus = r.get<double>();
  m.damping = r.get<double>();
  m.node_mass = r.get<double>();
  m.bottom_wall = r.get<int>();
  m.top_wall = r.get<int>();
  const std::size_t n = m.position.size();
  if (m.velocity.size() != n || m.force.size() != n || m.rest_length.size() != n || m.n_right < 2 ||
      m.n_right + 2 > n)
    throw RunError(what + ": corrupt membrane");
  return m;
}

void put_protocol(BinaryWriter& w, const protocols::ProtocolState& s) {
  w.put(s.stage);
  w.put(s.stage_steps);
  w.put(s.compaction.started);
  w.put(s.compaction.servo);
  w.put_vector(s.compaction.smooth);
  w.put(s.compaction.steps);
  w.put(s.compaction.converged);
  w.put(s.peak_kinetic_energy);
  w.put(s.held);
  w.put(s.learned_x);
  w.put(s.learned_y);
  w.put(s.h0);
  w.put(s.shear_rate);
  w.put(s.inertial_number);
  w.put(s.max_rate);
  w.put(s.axial_strain);
  w.put(s.relaxation_converged);
  w.put(s.confining_converged);
  w.put(s.breakage_on);
  w.put(s.n_break_events);
  w.put(s.crusher.n_vetoed);
  w.put(s.crusher.n_mesh_failures);
  w.put_vector(s.crusher.vetoed_ids);
  std::vector<std::int64_t> ids;
  std::vector<int> failures;
  for (const auto& [id, n] : s.crusher.unmeshable_ids) {
    ids.push_back(id);
    failures.push_back(n);
  }
  w.put_vector(ids);
  w.put_vector(failures);
}

protocols::ProtocolState get_protocol(BinaryReader& r) {
  protocols::ProtocolState s;
  s.stage = r.get<int>();
  s.stage_steps = r.get<std::int64_t>();
  s.compaction.started = r.get<bool>();
  s.compaction.servo = r.get<bool>();
  s.compaction.smooth = r.get_vector<double>();
  s.compaction.steps = r.get<std::int64_t>();
  s.compaction.converged = r.get<bool>();
  s.peak_kinetic_energy = r.get<double>();
  s.held = r.get<std::int64_t>();
  s.learned_x = r.get<double>();
  s.learned_y = r.get<double>();
  s.h0 = r.get<double>();
  s.shear_rate = r.get<double>();
  s.inertial_number = r.get<double>();
  s.max_rate = r.get<double>();
  s.axial_strain = r.get<double>();
  s.relaxation_converged = r.get<bool>();
  s.confining_converged = r.get<bool>();
  s.breakage_on = r.get<bool>();
  s.n_break_events = r.get<std::int64_t>();
  s.crusher.n_vetoed = r.get<std::int64_t>();
  s.crusher.n_mesh_failures = r.get<std::int64_t>();
  s.crusher.vetoed_ids = r.get_vector<std::int64_t>();
  const auto ids = r.get_vector<std::int64_t>();
  const auto failures = r.get_vector<int>();
  if (ids.size() != failures.size()) throw RunError("checkpoint: corrupt breakage bookkeeping");
  for (std::size_t k = 0; k < ids.size(); ++k) s.crusher.unmeshable_ids.emplace_back(ids[k], failures[k]);
  return s;
}

}  // namespace

Checkpoint make_checkpoint(const dem::World& w, const protocols::ProtocolState& st, std::string observer) {
  return {w.params(), w.particles(), w.walls(), w.restart_data(), st, std::move(observer)};
}

std::string encode_checkpoint(const Checkpoint& c) {
  BinaryWriter w;
  w.put(c.params);
  put_particles(w, c.particles);
  w.put_vector(c.walls);
  w.put(c.restart.time);
  w.put(c.restart.step);
  w.put(c.restart.next_id);
  w.put(c.restart.dt);
  w.put(c.restart.field);
  w.put_vector(c.restart.contacts);
  w.put_vector(c.restart.wall_contacts);
  put_membrane(w, c.restart.membrane);
  put_protocol(w, c.protocol);
  w.put_string(c.observer);
  BinaryWriter file;
  for (char m : kMagic) file.put(m);
  file.put(kVersion);
  file.put_string(w.bytes());
  file.put(fnv1a(w.bytes()));
  return file.bytes();
}

Checkpoint decode_checkpoint(const std::string& bytes, const std::string& what) {
  BinaryReader file(bytes.data(), bytes.size(), what);
  for (char m : kMagic) {
    if (file.get<char>() != m) throw RunError(what + ": not a Talus checkpoint");
  }
  if (file.get<std::uint32_t>() != kVersion) throw RunError(what + ": checkpoint of another format version");
  const std::string payload = file.get_string();
  if (file.get<std::uint64_t>() != fnv1a(payload) || !file.done())
    throw RunError(what + ": checksum mismatch (the file is corrupt)");
  BinaryReader r(payload.data(), payload.size(), what);
  Checkpoint c;
  c.params = r.get<dem::DemParams>();
  c.particles = get_particles(r);
  c.walls = r.get_vector<dem::Wall>();
  c.restart.time = r.get<double>();
  c.restart.step = r.get<std::int64_t>();
  c.restart.next_id = r.get<std::int64_t>();
  c.restart.dt = r.get<double>();
  c.restart.field = r.get<dem::AffineField>();
  c.restart.contacts = r.get_vector<dem::Contact>();
  c.restart.wall_contacts = r.get_vector<dem::WallContact>();
  c.restart.membrane = get_membrane(r, what);
  c.protocol = get_protocol(r);
  c.observer = r.get_string();
  if (!r.done()) throw RunError(what + ": trailing data (the file is corrupt)");
  return c;
}

void write_checkpoint(const std::filesystem::path& case_dir, const Checkpoint& c) {
  namespace fs = std::filesystem;
  const fs::path dir = case_dir / "checkpoint";
  fs::create_directories(dir);
  const fs::path tmp = dir / ".state.bin.tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    const std::string bytes = encode_checkpoint(c);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw RunError("cannot write " + tmp.string());
  }
  // The newest becomes the previous by a hard link renamed over state.prev.bin, and only then is the new
  // one renamed over state.bin: each rename replaces its target atomically, so at every instant - also
  // when the process is killed in between - state.bin is a whole checkpoint, the old or the new one.
  std::error_code ec;
  if (fs::exists(dir / "state.bin")) {
    const fs::path link = dir / ".state.prev.bin.tmp";
    fs::remove(link, ec);
    fs::create_hard_link(dir / "state.bin", link, ec);
    if (ec) fs::copy_file(dir / "state.bin", link, fs::copy_options::overwrite_existing, ec);
    if (!ec) fs::rename(link, dir / "state.prev.bin", ec);
    if (ec)
      throw RunError("cannot keep " + (dir / "state.bin").string() +
                     " as the previous checkpoint: " + ec.message());
  }
  fs::rename(tmp, dir / "state.bin", ec);
  if (ec) throw RunError("cannot rename " + tmp.string() + ": " + ec.message());
}

Checkpoint read_checkpoint(const std::filesystem::path& case_dir, std::string* note) {
  const std::filesystem::path dir = case_dir / "checkpoint";
  std::string why;
  for (const char* name : {"state.bin", "state.prev.bin"}) {
    const std::filesystem::path p = dir / name;
    std::ifstream in(p, std::ios::binary);
    if (!in) {
      why += (why.empty() ? "" : "; ") + p.string() + ": missing";
      continue;
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    try {
      Checkpoint c = decode_checkpoint(ss.str(), p.string());
      if (note) *note = why;
      return c;
    } catch (const RunError& e) {
      why += (why.empty() ? "" : "; ") + std::string(e.what());
    }
  }
  throw RunError("no usable checkpoint: " + why);
}

dem::World restore_world(Checkpoint& c) {
  dem::World w(c.params, std::move(c.particles), std::move(c.walls));
  w.restore(std::move(c.restart));
  return w;
}

}  // namespace talus::io
