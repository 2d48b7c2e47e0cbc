#pragma once
// Checkpoints of a running case (INTERFACE.md `checkpoint/`): the DEM world, the protocol's state and the
// observer's own bookkeeping (an opaque blob the app layer encodes), so that `talus resume` continues the
// run and finishes with the same result files as an uninterrupted run.
//
// Files: DIR/checkpoint/state.bin (the newest) and state.prev.bin (the one before). Each is written to a
// temporary name and renamed into place, the newest only after the previous one was moved aside, so a run
// killed at any moment leaves at least one complete checkpoint. A file is a magic word, a format version,
// the payload length, the payload and an FNV-1a checksum of the payload: a torn or corrupted file is
// recognised and resume falls back to the previous one.
#include <filesystem>
#include <string>

#include "core/fields.hpp"
#include "dem/world.hpp"
#include "protocols/state.hpp"

namespace talus::io {

struct Checkpoint {
  dem::DemParams params;  // the World's effective parameters (friction of the current stage included)
  dem::Particles particles;
  std::vector<dem::Wall> walls;
  dem::WorldRestart restart;
  protocols::ProtocolState protocol;
  std::string observer;  // the observer's state, encoded by its owner
};

// Every field once, with its name, in the order a checkpoint file stores them.
template <MaybeConst<Checkpoint> S, class F>
void fields(S& s, F&& f) {
  f("params", s.params);
  f("particles", s.particles);
  f("walls", s.walls);
  f("restart", s.restart);
  f("protocol", s.protocol);
  f("observer", s.observer);
}

// The checkpoint of a World at the end of a step.
Checkpoint make_checkpoint(const dem::World& w, const protocols::ProtocolState& st, std::string observer);

// Writes `c` as DIR/checkpoint/state.bin, keeping the one before as state.prev.bin.
void write_checkpoint(const std::filesystem::path& case_dir, const Checkpoint& c);

// Reads the newest valid checkpoint of a case folder: state.bin, or state.prev.bin if state.bin is
// missing or corrupt (`note` then says why). Throws RunError naming both files if neither is usable.
Checkpoint read_checkpoint(const std::filesystem::path& case_dir, std::string* note = nullptr);

// The World a checkpoint describes.
dem::World restore_world(Checkpoint& c);

// Encoding of one checkpoint file's content (exposed for tests).
std::string encode_checkpoint(const Checkpoint& c);
Checkpoint decode_checkpoint(const std::string& bytes, const std::string& what);

}  // namespace talus::io
