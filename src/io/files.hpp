#pragma once
// Safe output: results are written to a temporary name and renamed into place, so a run killed at any
// moment leaves the old file or the new one, never a torn one; an output folder that already holds
// results is refused unless the user asked to overwrite.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace talus::io {

// Writes `content` to `path` atomically (temporary file in the same folder, then rename).
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

// A text file written incrementally under a temporary name and renamed into place by commit().
// If the object is destroyed without commit() the partial file stays under its temporary name.
class AtomicStream {
 public:
  explicit AtomicStream(std::filesystem::path path);
  // Continues the temporary file of an earlier, interrupted writer: it is cut back to `resume_at` bytes
  // (where a checkpoint recorded it) and written on from there. Throws RunError if it is shorter.
  AtomicStream(std::filesystem::path path, std::uint64_t resume_at);
  std::ofstream& stream() { return out_; }
  // Flushes and returns the length written so far (what a checkpoint records).
  std::uint64_t offset();
  void commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::ofstream out_;
};

// Whether a folder entry's name is one that a talus command writes (a result file or folder, or the hidden
// temporary of one): the entries an output folder is refused for, and the ones --force removes.
bool is_result_entry(const std::string& name);

// Creates `dir` if needed. Throws InputError if it holds results (is_result_entry) and `force` is false;
// with `force`, removes those first. Anything else in it (the case file, notes) is left as it is.
void prepare_output_dir(const std::filesystem::path& dir, bool force);

// Shortest decimal text that reads back to the same double (empty for "no value").
std::string format_double(double v);

}  // namespace talus::io
