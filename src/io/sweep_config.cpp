#include "io/sweep_config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <utility>

#include "core/error.hpp"
#include "io/case_config.hpp"
#include "io/files.hpp"
#include "io/toml_reader.hpp"

namespace talus::io {
namespace {

namespace fs = std::filesystem;

// Beyond this a sweep is almost certainly a mistake in [vary] (and its folders would flood the disk).
constexpr std::size_t kMaxCases = 10000;
constexpr std::size_t kMaxNameLength = 200;

// One key = value of a sweep table, nested tables flattened to dotted keys.
struct Entry {
  std::string key;
  const toml::node* value = nullptr;
  int line = 0;
  int column = 0;
};

bool written_before(const Entry& a, const Entry& b) {
  return std::tie(a.line, a.column) < std::tie(b.line, b.column);
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(int line, const std::string& key, const std::string& what,
                         const std::string& expected = {}) const {
    throw InputError({file_, line, key}, what, expected);
  }

 private:
  std::string file_;
};

int line_of(const toml::node& n) {
  return static_cast<int>(n.source().begin.line);
}

bool is_config_key(std::string_view key) {
  if (key.empty() || key.front() == '.' || key.back() == '.' || key.find("..") != std::string_view::npos)
    return false;
  return std::all_of(key.begin(), key.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

// The entries of a table in the order they are written (toml++ keeps tables sorted by key), with
// `"sample.seed" = 1` and `[set.sample] seed = 1` read alike.
void flatten(const Reader& r, const toml::table& t, const std::string& prefix, std::vector<Entry>& out) {
  for (auto&& [k, v] : t) {
    const std::string key = prefix + std::string(k.str());
    if (const toml::table* sub = v.as_table()) {
      flatten(r, *sub, key + ".", out);
      continue;
    }
    if (!is_config_key(key))
      r.fail(line_of(v), key, "not a config key", "a dotted key such as test.confining_pressure");
    out.push_back({key, &v, line_of(v), static_cast<int>(v.source().begin.column)});
  }
  std::stable_sort(out.begin(), out.end(), written_before);
}

std::string toml_string(std::string_view s) {
  std::string q = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        q += "\\\"";
        break;
      case '\\':
        q += "\\\\";
        break;
      case '\n':
        q += "\\n";
        break;
      case '\t':
        q += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
          q += fmt::format("\\u{:04X}", static_cast<unsigned>(c));
        else
          q += c;
    }
  }
  return q + "\"";
}

// TOML text of a value, read back by `--set` to the same value (a float stays a float).
std::string toml_text(const Reader& r, const std::string& key, const toml::node& n) {
  if (const auto* s = n.as_string()) return toml_string(s->get());
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* f = n.as_floating_point()) {
    std::string t = format_double(f->get());
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // not for inf and nan
    return t;
  }
  if (const auto* a = n.as_array()) {
    std::string t = "[";
    for (std::size_t k = 0; k < a->size(); ++k) t += (k ? ", " : "") + toml_text(r, key, *a->get(k));
    return t + "]";
  }
  r.fail(line_of(n), key, "found a table, date or time", "a string, number, boolean or array");
}

// Characters that need no quoting in a shell and mean nothing special to a file system.
bool safe_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) ||
         std::string_view("._+-=").find(c) != std::string_view::npos;
}

// Folder-name text of a value: strings without their quotes, characters a shell or file system would
// trip on replaced by '-', spaces dropped ("0.5 MPa" -> "0.5MPa").
std::string name_part(const Reader& r, const std::string& key, const toml::node& n) {
  const std::string raw = n.is_string() ? std::string(n.as_string()->get()) : toml_text(r, key, n);
  std::string out;
  for (char c : raw) {
    if (c == ' ') continue;
    out += safe_char(c) ? c : '-';
  }
  return out;
}

bool safe_name(const std::string& name) {
  if (name.empty() || name.size() > kMaxNameLength || name.front() == '.' || name.front() == '-')
    return false;
  return std::all_of(name.begin(), name.end(), safe_char);
}

// Keys a sweep may not set: the case name is the sweep's, and the thread count is `--threads` (results
// do not depend on it, so it is not a parameter of the study).
void check_settable(const Reader& r, const Entry& e) {
  if (e.key == "name")
    r.fail(e.line, e.key, "the case name is given by the sweep", "a [[case]] name, or names from [vary]");
  if (e.key == "run.threads")
    r.fail(e.line, e.key, "the thread count of the cases is set on the command line",
           "talus sweep --threads N");
}

// Sets `o` in a case's overrides: a later value of the same key replaces the earlier one in place.
void assign(std::vector<SweepOverride>& list, SweepOverride o) {
  for (SweepOverride& x : list) {
    if (x.key == o.key) {
      x = std::move(o);
      return;
    }
  }
  list.push_back(std::move(o));
}

std::string type_of(const toml::node& n) {
  if (n.is_table()) return "a table";
  if (n.is_array()) return "an array";
  if (n.is_string()) return "a string";
  if (n.is_number()) return "a number";
  if (n.is_boolean()) return "a boolean";
  return "a date or time";
}

// Everything the sweep file says, before the cases are put together.
struct SweepFile {
  fs::path base;
  std::vector<SweepOverride> common;  // [set]
  struct Varied {
    std::string key;
    std::string label;  // the key's last part, or the whole key when two varied keys share it
    const toml::array* values = nullptr;
  };
  std::vector<Varied> vary;
  std::vector<Entry> keys;  // every key set or varied anywhere, for the column order
};

void check_top_level(const Reader& r, const toml::table& root) {
  const std::set<std::string> known = {"base", "set", "vary", "case"};
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    if (known.count(key)) continue;
    const std::string near = nearest(key, known);
    r.fail(static_cast<int>(k.source().begin.line), key,
           "unknown key" + (near.empty() ? std::string{} : "; did you mean '" + near + "'?"),
           "base, [set], [vary] or [[case]]");
  }
}

fs::path read_base(const Reader& r, const toml::table& root, const fs::path& dir) {
  const toml::node* n = root.get("base");
  if (!n) r.fail(0, "base", "missing required value", "the case file to vary, relative to the sweep file");
  if (!n->is_string()) r.fail(line_of(*n), "base", "found " + type_of(*n), "a file name string");
  fs::path p(n->as_string()->get());
  if (p.is_relative()) p = dir / p;
  p = fs::absolute(p).lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    r.fail(line_of(*n), "base", "case file " + p.string() + " not found",
           "a case file, relative to the sweep file or absolute");
  return p;
}

const toml::table* table_or_null(const Reader& r, const toml::table& t, std::string_view key,
                                 const std::string& path) {
  const toml::node* n = t.get(key);
  if (n && !n->is_table()) r.fail(line_of(*n), path, "found " + type_of(*n), "a table");
  return n ? n->as_table() : nullptr;
}

std::vector<SweepOverride> read_overrides(const Reader& r, const toml::table* t, std::vector<Entry>& keys) {
  std::vector<SweepOverride> out;
  if (!t) return out;
  std::vector<Entry> entries;
  flatten(r, *t, "", entries);
  for (const Entry& e : entries) {
    check_settable(r, e);
    out.push_back({e.key, toml_text(r, e.key, *e.value), e.line});
    keys.push_back(e);
  }
  return out;
}

void read_vary(const Reader& r, const toml::table* t, SweepFile& f) {
  if (!t) return;
  std::vector<Entry> entries;
  flatten(r, *t, "", entries);
  std::map<std::string, int> leaves;
  for (const Entry& e : entries) {
    check_settable(r, e);
    const toml::array* a = e.value->as_array();
    if (!a || a->empty())
      r.fail(e.line, e.key, a ? "empty list" : "found " + type_of(*e.value), "a list of values [a, b, ...]");
    for (const SweepOverride& o : f.common) {
      if (o.key == e.key) r.fail(e.line, e.key, "is both in [set] and in [vary]", "one of the two");
    }
    for (const toml::node& v : *a) toml_text(r, e.key, v);
    const std::string leaf = e.key.substr(e.key.rfind('.') + 1);
    ++leaves[leaf];
    f.vary.push_back({e.key, leaf, a});
    f.keys.push_back(e);
  }
  for (SweepFile::Varied& v : f.vary) {
    if (leaves[v.label] > 1) v.label = v.key;
  }
}

// The cartesian product of the varied lists, the first key varying slowest.
void add_product(const Reader& r, const SweepFile& f, std::vector<SweepCase>& cases) {
  if (f.vary.empty()) return;
  std::size_t total = 1;
  for (const SweepFile::Varied& v : f.vary) {
    total *= v.values->size();
    if (total > kMaxCases)
      r.fail(line_of(*v.values), v.key, "[vary] gives more than " + std::to_string(kMaxCases) + " cases",
             "fewer values");
  }
  for (std::size_t n = 0; n < total; ++n) {
    SweepCase c;
    c.overrides = f.common;
    std::size_t stride = total;
    for (const SweepFile::Varied& v : f.vary) {
      stride /= v.values->size();
      const toml::node& value = *v.values->get((n / stride) % v.values->size());
      if (c.name.empty()) c.line = line_of(value);
      assign(c.overrides, {v.key, toml_text(r, v.key, value), line_of(value)});
      const std::string part = v.label + "=" + name_part(r, v.key, value);
      c.name += (c.name.empty() ? "" : "_") + part;
      if (v.key != kSeedKey) c.configuration_name += (c.configuration_name.empty() ? "" : "_") + part;
    }
    cases.push_back(std::move(c));
  }
}

SweepCase read_case(const Reader& r, const toml::table& t, std::size_t index, SweepFile& f) {
  const std::string path = "case[" + std::to_string(index) + "]";
  for (auto&& [k, v] : t) {
    if (k.str() != "name" && k.str() != "set")
      r.fail(static_cast<int>(k.source().begin.line), path + "." + std::string(k.str()), "unknown key",
             "name and set");
  }
  SweepCase c;
  c.line = line_of(t);
  c.overrides = f.common;
  std::vector<Entry> own;
  for (const SweepOverride& o : read_overrides(r, table_or_null(r, t, "set", path + ".set"), own)) {
    assign(c.overrides, o);
  }
  if (const toml::node* n = t.get("name")) {
    if (!n->is_string()) r.fail(line_of(*n), path + ".name", "found " + type_of(*n), "a string");
    c.name = n->as_string()->get();
    c.configuration_name = c.name;
    if (!safe_name(c.name))
      r.fail(line_of(*n), path + ".name", "'" + c.name + "' is not a safe folder name",
             "letters, digits and . _ + - =, not starting with . or -, at most 200 characters");
  } else {
    std::map<std::string, int> leaves;
    for (const Entry& e : own) ++leaves[e.key.substr(e.key.rfind('.') + 1)];
    for (const Entry& e : own) {
      const std::string leaf = e.key.substr(e.key.rfind('.') + 1);
      const std::string part = (leaves[leaf] > 1 ? e.key : leaf) + "=" + name_part(r, e.key, *e.value);
      c.name += (c.name.empty() ? "" : "_") + part;
      if (e.key != kSeedKey) c.configuration_name += (c.configuration_name.empty() ? "" : "_") + part;
    }
    if (c.name.empty()) r.fail(c.line, path, "a case without a name or a set table", "name = \"...\"");
  }
  f.keys.insert(f.keys.end(), own.begin(), own.end());
  return c;
}

void add_explicit(const Reader& r, const toml::table& root, SweepFile& f, std::vector<SweepCase>& cases) {
  const toml::node* n = root.get("case");
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables())
    r.fail(line_of(*n), "case", "found " + type_of(*n), "an array of tables [[case]]");
  for (std::size_t i = 0; i < a->size(); ++i) cases.push_back(read_case(r, *a->get(i)->as_table(), i, f));
}

void check_names(const Reader& r, const std::vector<SweepCase>& cases) {
  std::map<std::string, int> seen;
  for (const SweepCase& c : cases) {
    if (!safe_name(c.name))
      r.fail(c.line, "case", "case name '" + c.name + "' is not a safe folder name",
             "values that give a name of at most 200 characters, or a [[case]] with a name");
    auto [it, fresh] = seen.emplace(c.name, c.line);
    if (!fresh)
      r.fail(c.line, "case",
             "two cases are named '" + c.name + "' (the other at line " + std::to_string(it->second) + ")",
             "unique case names");
  }
}

// Every key set or varied, in the order the sweep file first names it.
std::vector<std::string> column_order(std::vector<Entry> keys) {
  std::stable_sort(keys.begin(), keys.end(), written_before);
  std::vector<std::string> out;
  for (const Entry& e : keys) {
    if (std::find(out.begin(), out.end(), e.key) == out.end()) out.push_back(e.key);
  }
  return out;
}

// load_case reports a bad override at `--set` (the value came from an override); the user wrote it in the
// sweep file, so that is where the message points.
InputError in_sweep_file(const InputError& e, const SweepPlan& plan, const SweepCase& c) {
  const InputLocation& w = e.where();
  if (w.file != "--set" || w.key.empty()) return e;
  for (auto o = c.overrides.rbegin(); o != c.overrides.rend(); ++o) {
    if (o->key != w.key && !o->key.starts_with(w.key + ".")) continue;
    const std::string prefix = w.file + ": " + w.key + ": ";
    std::string what = e.what();
    if (what.starts_with(prefix)) what = what.substr(prefix.size());
    return InputError({plan.file, o->line, w.key}, what);
  }
  return e;
}

std::string cell_text(const toml::node& n) {
  if (const auto* s = n.as_string()) return std::string(s->get());
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* f = n.as_floating_point()) return format_double(f->get());
  std::ostringstream os;
  n.visit([&os](auto&& v) { os << v; });
  return os.str();
}

// A configuration without what results do not depend on (the case's name, its thread count), as text:
// two cases with the same key give the same results.
std::string results_key(toml::table t) {
  t.erase("name");
  if (toml::table* run = t["run"].as_table()) run->erase("threads");
  std::ostringstream os;
  os << t;
  return os.str();
}

// The same without the seed: cases with the same key are seeds of one configuration.
std::string configuration_key(toml::table t) {
  if (toml::table* sample = t["sample"].as_table()) sample->erase("seed");
  return results_key(std::move(t));
}

// Loads every case's configuration as `talus run` will, so that nothing runs unless all cases are valid;
// marks the cases that repeat an earlier one, and gathers the seeds of each configuration.
void validate(SweepPlan& plan) {
  std::map<std::string, int> first;          // results key -> first case with it
  std::map<std::string, int> configuration;  // configuration key -> its index
  for (SweepCase& c : plan.cases) {
    try {
      LoadedCase loaded = load_case(plan.base.string(), c.run_overrides());
      c.resolved_toml = std::move(loaded.resolved_toml);
      c.breakage = loaded.value.breakage.enabled;
    } catch (const InputError& e) {
      throw in_sweep_file(e, plan, c);
    }
    const toml::table resolved =
        toml::parse(std::string_view(c.resolved_toml), std::string("config.resolved.toml"));
    for (const std::string& key : plan.columns) {
      const toml::node_view v = resolved.at_path(key);
      c.column_values.push_back(v ? cell_text(*v.node()) : std::string{});
    }
    const int index = static_cast<int>(&c - plan.cases.data());
    const auto [it, fresh] = first.emplace(results_key(resolved), index);
    if (!fresh) c.same_as = it->second;
    const auto [at, added] =
        configuration.emplace(configuration_key(resolved), static_cast<int>(plan.configurations.size()));
    if (added) {
      const std::string stem = plan.base.stem().string();
      plan.configurations.push_back({c.configuration_name.empty() ? stem : c.configuration_name, {}});
    }
    c.configuration = at->second;
    if (c.same_as < 0)
      plan.configurations[static_cast<std::size_t>(c.configuration)].cases.push_back(
          static_cast<std::size_t>(index));
  }
}

// `text` has been through TomlDocument (empty, binary and malformed files are its errors); the walk over
// arbitrary values needs toml++ itself.
SweepPlan build(const std::string& text, const std::string& name, const fs::path& dir) {
  const Reader r(name);
  const toml::table root = toml::parse(std::string_view(text), name);
  check_top_level(r, root);
  SweepFile f;
  f.base = read_base(r, root, dir);
  f.common = read_overrides(r, table_or_null(r, root, "set", "set"), f.keys);
  read_vary(r, table_or_null(r, root, "vary", "vary"), f);
  SweepPlan plan;
  plan.file = name;
  plan.base = f.base;
  add_product(r, f, plan.cases);
  add_explicit(r, root, f, plan.cases);
  if (plan.cases.empty()) {
    SweepCase single;
    single.name = name_part(r, "base", toml::value<std::string>(f.base.stem().string()));
    single.configuration_name = single.name;
    single.overrides = f.common;
    plan.cases.push_back(std::move(single));
  }
  if (plan.cases.size() > kMaxCases)
    r.fail(0, "case", "more than " + std::to_string(kMaxCases) + " cases", "fewer cases");
  check_names(r, plan.cases);
  plan.columns = column_order(f.keys);
  validate(plan);
  return plan;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::vector<std::string> SweepCase::run_overrides() const {
  std::vector<std::string> out;
  for (const SweepOverride& o : overrides) out.push_back(o.assignment());
  out.push_back("name=" + toml_string(name));
  return out;
}

SweepPlan load_sweep(const std::string& path) {
  TomlDocument::load(path);
  return build(read_text(path), path, fs::absolute(fs::path(path)).parent_path());
}

SweepPlan load_sweep_text(const std::string& text, const std::string& name, const fs::path& dir) {
  TomlDocument::parse(text, name);
  return build(text, name, dir);
}

std::string sweep_resolved_toml(const SweepPlan& plan) {
  std::string s = "# The cases of the sweep " + plan.file +
                  " in the order they are defined, each with every override it runs with.\n"
                  "# This file is itself a sweep file.\n";
  s += "base = " + toml_string(plan.base.string()) + "\n";
  for (const SweepCase& c : plan.cases) {
    s += "\n[[case]]\nname = " + toml_string(c.name) + "\nset = {";
    for (std::size_t k = 0; k < c.overrides.size(); ++k)
      s += (k ? ", " : " ") + toml_string(c.overrides[k].key) + " = " + c.overrides[k].value;
    s += c.overrides.empty() ? "}\n" : " }\n";
  }
  return s;
}

}  // namespace talus::io
