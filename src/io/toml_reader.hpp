#pragma once
// Validated reading of TOML input files (case configs, FE specs, lab tests, sweeps).
// Every getter checks type, unit and range and throws talus::InputError naming FILE:LINE: KEY and what
// was expected; finish() refuses keys that nobody read (suggesting the nearest valid key).
// Every value read, defaults included, is recorded in SI into a "resolved" table that is written out as
// config.resolved.toml, so results always carry the effective configuration.
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>
#include "core/error.hpp"
#include "core/vec2.hpp"
#include "io/units.hpp"

namespace talus::io {

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static Range closed(double lo, double hi) { return {lo, hi, true, true}; }
  static Range half_open(double lo, double hi) { return {lo, hi, true, false}; }  // [lo, hi)
};

class TomlDocument;

// A view of one table of a document, with its dotted path for messages.
class TomlView {
 public:
  bool has(std::string_view key) const;
  double number(std::string_view key, Dim dim, std::optional<double> def = std::nullopt, Range range = {});
  long integer(std::string_view key, std::optional<long> def = std::nullopt,
               long min = std::numeric_limits<long>::min(), long max = std::numeric_limits<long>::max());
  // An integer in [min, max], or "auto" (also when absent): nullopt, recorded as "auto".
  std::optional<long> integer_or_auto(std::string_view key, long min,
                                      long max = std::numeric_limits<long>::max());
  bool boolean(std::string_view key, std::optional<bool> def = std::nullopt);
  std::string string(std::string_view key, std::optional<std::string> def = std::nullopt);
  std::string choice(std::string_view key, std::initializer_list<std::string_view> allowed,
                     std::optional<std::string> def = std::nullopt);
  // An array of distinct names, each one of `allowed` (the default when absent).
  std::vector<std::string> choices(std::string_view key, std::initializer_list<std::string_view> allowed,
                                   const std::vector<std::string>& def);
  Vec2 point(std::string_view key, Dim dim, std::optional<Vec2> def = std::nullopt);
  std::vector<Vec2> points(std::string_view key, Dim dim) { return points(key, dim, dim); }
  // Pairs whose two coordinates are different quantities (a sieve size and a percentage).
  std::vector<Vec2> points(std::string_view key, Dim dim_x, Dim dim_y);
  std::vector<double> numbers(std::string_view key, Dim dim);
  // A sub-table; an empty view (every getter falls back to its default) when absent.
  TomlView table(std::string_view key);
  // Elements of an array of tables ([[key]]); empty when absent.
  std::vector<TomlView> tables(std::string_view key);
  // Throws on the first key of this table that no getter asked for.
  void finish() const;
  // Marks a key as known without reading it (for keys handled elsewhere).
  void allow(std::string_view key) { known_.insert(std::string(key)); }

  std::string path(std::string_view key) const;
  InputLocation where(std::string_view key) const;
  [[noreturn]] void fail(std::string_view key, const std::string& what,
                         const std::string& expected = {}) const;

 private:
  friend class TomlDocument;
  TomlView(TomlDocument* doc, const toml::table* table, std::string prefix, bool record)
      : doc_(doc), table_(table), prefix_(std::move(prefix)), record_(record) {}
  const toml::node* get(std::string_view key);
  int line_of(std::string_view key) const;
  std::string file_of(std::string_view key) const;
  void record_number(std::string_view key, double v);

  TomlDocument* doc_;
  const toml::table* table_;  // null for an absent table
  std::string prefix_;        // "rock." for the [rock] table
  bool record_;               // arrays of tables are not echoed into the resolved table
  std::set<std::string> known_;
};

class TomlDocument {
 public:
  // Reads and parses a file; missing, unreadable, empty, binary or malformed files are InputErrors.
  static TomlDocument load(const std::string& path);
  static TomlDocument parse(std::string_view text, const std::string& name);
  TomlDocument(TomlDocument&&) noexcept;
  TomlDocument& operator=(TomlDocument&&) noexcept;
  ~TomlDocument();

  // Applies a `--set KEY=VALUE` override before reading: VALUE is parsed as a TOML value, and taken as
  // a plain string when it is not one (so `--set test.boundary=walls` works). A message about the value
  // (or a table the override created) names `--set` as its file, with no line.
  void set_override(std::string_view assignment);
  TomlView root();
  const std::string& file() const { return file_; }
  // The effective configuration read so far, as TOML text (SI values, defaults included).
  std::string resolved_toml() const;
  toml::table& resolved();

 private:
  TomlDocument();
  friend class TomlView;
  std::string file_;
  std::unique_ptr<toml::table> table_;
  std::unique_ptr<toml::table> resolved_;
  std::set<std::string> overridden_;  // dotted paths of the values and tables --set put in
};

// Levenshtein-nearest candidate, for "did you mean" suggestions (empty when nothing is close).
std::string nearest(std::string_view word, const std::set<std::string>& candidates);

}  // namespace talus::io
