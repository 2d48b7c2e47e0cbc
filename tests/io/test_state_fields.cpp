// The state structs' field lists (fields(s, f)): every member of every struct is listed, in declaration
// order; a checkpoint round trip gives back every listed field, set to values that differ from the
// defaults; and the protocol state's bytes are those of checkpoint format version 1, which wrote the fields
// one by one.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "io/binary.hpp"
#include "io/checkpoint.hpp"
#include "run_observer.hpp"

using namespace talus;

namespace {

// Sets every field (recursively) to a value that differs from a default-constructed one: numbers from a
// counter, booleans flipped, vectors of three such elements, strings "s<n>".
struct Fill {
  int n = 0;
  template <class T>
  void operator()(const char*, T& v) {
    set(v);
  }
  template <class T>
  void set(T& v) {
    if constexpr (io::HasFields<T>) {
      fields(v, *this);
    } else if constexpr (std::is_same_v<T, bool>) {
      v = !v;
    } else if constexpr (std::is_enum_v<T>) {
      v = static_cast<T>(1 + n++ % 2);
    } else if constexpr (std::is_arithmetic_v<T>) {
      v = static_cast<T>(7 + n++);
    } else if constexpr (std::is_same_v<T, Vec2>) {
      v = {0.25 + n, 0.5 + n};
      ++n;
    } else if constexpr (std::is_same_v<T, std::string>) {
      v = "s" + std::to_string(n++);
    } else if constexpr (io::IsPair<T>::value) {
      set(v.first);
      set(v.second);
    } else if constexpr (io::IsVector<T>::value) {
      v.resize(3);
      for (auto& e : v) set(e);
    } else if constexpr (io::IsOptional<T>::value) {
      v.emplace();
      set(*v);
    }
    // Any other value (a plain struct without a list, stored as its bytes) keeps its default.
  }
};

// The paths of the fields in which two values differ (doubles bit for bit, plain structs byte for byte).
template <class T>
void differences(const std::string& path, const T& a, const T& b, std::vector<std::string>& out) {
  if constexpr (io::HasFields<const T>) {
    std::vector<const void*> bs;
    fields(b, [&](const char*, const auto& m) { bs.push_back(&m); });
    std::size_t k = 0;
    fields(a, [&](const char* name, const auto& m) {
      using M = std::remove_cvref_t<decltype(m)>;
      differences(path + "." + name, m, *static_cast<const M*>(bs[k++]), out);
    });
  } else if constexpr (io::IsVector<T>::value) {
    if (a.size() != b.size()) {
      out.push_back(path + " (size)");
      return;
    }
    for (std::size_t k = 0; k < a.size(); ++k)
      differences(path + "[" + std::to_string(k) + "]", a[k], b[k], out);
  } else if constexpr (io::IsPair<T>::value) {
    differences(path + ".first", a.first, b.first, out);
    differences(path + ".second", a.second, b.second, out);
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (a != b) out.push_back(path);
  } else if constexpr (io::IsOptional<T>::value) {
    if (a.has_value() != b.has_value()) {
      out.push_back(path + " (presence)");
    } else if (a) {
      differences(path, *a, *b, out);
    }
  } else {
    static_assert(std::is_trivially_copyable_v<T>);
    if (std::memcmp(&a, &b, sizeof(T)) != 0) out.push_back(path);
  }
}

// Every byte of the struct belongs to a listed member or is padding before a member (less than its
// alignment) or at the end (less than the struct's): a member left out of the list leaves a gap. The list
// also follows the declaration order. Recurses into nested lists.
template <class S>
void expect_fields_cover(const char* what) {
  S s{};
  struct Member {
    std::size_t offset, size, align;
  };
  std::vector<Member> members;
  fields(s, [&](const char* name, auto& m) {
    using M = std::remove_cvref_t<decltype(m)>;
    const auto offset =
        static_cast<std::size_t>(reinterpret_cast<const char*>(&m) - reinterpret_cast<const char*>(&s));
    if (!members.empty()) {
      EXPECT_GT(offset, members.back().offset) << what << "." << name << ": out of order";
    }
    members.push_back({offset, sizeof(M), alignof(M)});
    if constexpr (io::HasFields<M>) expect_fields_cover<M>(name);
  });
  std::size_t end = 0;
  for (const Member& m : members) {
    EXPECT_LT(m.offset - end, m.align) << what << ": a member before offset " << m.offset << " is not listed";
    end = m.offset + m.size;
  }
  EXPECT_LT(sizeof(S) - end, alignof(S)) << what << ": a member after offset " << end << " is not listed";
}

template <class S>
void expect_round_trip(const char* what) {
  S original{};
  Fill{}.set(original);
  io::BinaryWriter w;
  w.put_fields(original);
  io::BinaryReader r(w.bytes().data(), w.bytes().size(), what);
  S back{};
  r.get_fields(back);
  EXPECT_TRUE(r.done()) << what;
  std::vector<std::string> diff;
  differences(what, original, back, diff);
  EXPECT_TRUE(diff.empty()) << diff.front();
  // And the filled value differs from the default in every listed leaf: the round trip tests each one.
  std::vector<std::string> changed;
  differences(what, original, S{}, changed);
  EXPECT_FALSE(changed.empty()) << what;
}

// A filled membrane has three nodes and n_right 7, which the checkpoint reader refuses as corrupt (two
// chains of at least two nodes): give it a fourth node (distinct values) and two nodes on the right.
void make_whole(dem::Membrane& m) {
  m.position.push_back({9.25, 9.5});
  m.velocity.push_back({8.25, 8.5});
  m.force.push_back({7.25, 7.5});
  m.rest_length.push_back(6.5);
  m.n_right = 2;
}

}  // namespace

TEST(StateFields, EveryMemberOfEveryStateStructIsListed) {
  expect_fields_cover<protocols::ProtocolState>("ProtocolState");
  expect_fields_cover<coupling::CrusherState>("CrusherState");
  expect_fields_cover<protocols::CompactionState>("CompactionState");
  expect_fields_cover<app::ObserverState>("ObserverState");
  expect_fields_cover<app::PeakFigures>("PeakFigures");
  expect_fields_cover<analysis::GradingCurve>("GradingCurve");
  expect_fields_cover<dem::Particles>("Particles");
  expect_fields_cover<dem::WorldRestart>("WorldRestart");
  expect_fields_cover<io::Checkpoint>("Checkpoint");
  expect_fields_cover<app::QuasiStaticRecord>("QuasiStaticRecord");
  expect_fields_cover<analysis::MotionReference>("MotionReference");
  expect_fields_cover<io::SnapshotRecord>("SnapshotRecord");
  expect_fields_cover<dem::Membrane>("Membrane");
}

TEST(StateFields, EveryStateStructSurvivesTheRoundTrip) {
  expect_round_trip<protocols::ProtocolState>("ProtocolState");
  expect_round_trip<coupling::CrusherState>("CrusherState");
  expect_round_trip<protocols::CompactionState>("CompactionState");
  expect_round_trip<app::ObserverState>("ObserverState");
  expect_round_trip<app::PeakFigures>("PeakFigures");
  expect_round_trip<analysis::GradingCurve>("GradingCurve");
  expect_round_trip<dem::Particles>("Particles");
  expect_round_trip<dem::WorldRestart>("WorldRestart");
  expect_round_trip<app::QuasiStaticRecord>("QuasiStaticRecord");
  expect_round_trip<analysis::MotionReference>("MotionReference");
  expect_round_trip<io::SnapshotRecord>("SnapshotRecord");
  expect_round_trip<dem::Membrane>("Membrane");
  // The whole checkpoint, through its file encoding (magic word, version, checksum).
  io::Checkpoint c;
  Fill{}.set(c);
  make_whole(*c.restart.membrane);
  const io::Checkpoint back = io::decode_checkpoint(io::encode_checkpoint(c), "round trip");
  std::vector<std::string> diff;
  differences("Checkpoint", c, back, diff);
  EXPECT_TRUE(diff.empty()) << diff.front();
  // The observer's own encoding (an opaque string inside the checkpoint).
  app::ObserverState o;
  Fill{}.set(o);
  diff.clear();
  differences("ObserverState", o, app::decode_observer_state(app::encode_observer_state(o)), diff);
  EXPECT_TRUE(diff.empty()) << diff.front();
}

TEST(StateFields, TheProtocolStateBytesAreThoseOfFormatVersionOne) {
  // Version 1 wrote the protocol state field by field, in this order (the unmeshable ids as the vector of
  // ids and the vector of failure counts); the field list writes the same bytes, followed by the recent
  // break steps version 6 appended. (The observer's state and
  // the particles have gained fields since, which the format version says.)
  protocols::ProtocolState s;
  Fill{}.set(s);
  io::BinaryWriter v1;
  v1.put(s.stage);
  v1.put(s.stage_steps);
  v1.put(s.compaction.started);
  v1.put(s.compaction.servo);
  v1.put_vector(s.compaction.smooth);
  v1.put(s.compaction.steps);
  v1.put(s.compaction.converged);
  v1.put(s.peak_kinetic_energy);
  v1.put(s.held);
  v1.put(s.learned_x);
  v1.put(s.learned_y);
  v1.put(s.h0);
  v1.put(s.shear_rate);
  v1.put(s.inertial_number);
  v1.put(s.max_rate);
  v1.put(s.axial_strain);
  v1.put(s.relaxation_converged);
  v1.put(s.confining_converged);
  v1.put(s.breakage_on);
  v1.put(s.n_break_events);
  v1.put(s.crusher.n_vetoed);
  v1.put(s.crusher.n_mesh_failures);
  v1.put_vector(s.crusher.vetoed_ids);
  std::vector<std::int64_t> ids;
  std::vector<int> failures;
  for (const auto& [id, n] : s.crusher.unmeshable_ids) ids.push_back(id), failures.push_back(n);
  v1.put_vector(ids);
  v1.put_vector(failures);
  v1.put_vector(s.recent_break_steps);  // appended by format version 6
  io::BinaryWriter now;
  now.put_fields(s);
  EXPECT_EQ(now.bytes(), v1.bytes());
}
