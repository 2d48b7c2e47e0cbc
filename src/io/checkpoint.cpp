#include "io/checkpoint.hpp"

#include <fstream>
#include <optional>
#include <sstream>

#include "io/binary.hpp"
#include "io/files.hpp"

namespace talus::io {
namespace {

constexpr char kMagic[8] = {'T', 'A', 'L', 'U', 'S', 'C', 'K', 'P'};
// 2-4: ring anchors, motion references, the membrane; 5: field lists; 6: particles' birth steps, the
// observer's fragment lifetimes, the recent break steps
constexpr std::uint32_t kVersion = 6;

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

Checkpoint make_checkpoint(const dem::World& w, const protocols::ProtocolState& st, std::string observer) {
  return {w.params(), w.particles(), w.walls(), w.restart_data(), st, std::move(observer)};
}

std::string encode_checkpoint(const Checkpoint& c) {
  BinaryWriter w;
  w.put_fields(c);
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
  r.get_fields(c);
  if (!r.done()) throw RunError(what + ": trailing data (the file is corrupt)");
  if (c.restart.membrane && !dem::is_consistent(*c.restart.membrane))
    throw RunError(what + ": corrupt membrane");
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
