#include "io/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace talus::io {
namespace {

std::string describe_type(const toml::node* n) {
  if (!n) return "nothing";
  switch (n->type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date or time";
  }
}

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

std::string describe_range(const Range& r, Dim dim) {
  const std::string unit = si_unit(dim)[0] ? std::string(" ") + si_unit(dim) : std::string{};
  std::string s;
  if (std::isfinite(r.min)) s += (r.min_inclusive ? ">= " : "> ") + format_number(r.min) + unit;
  if (std::isfinite(r.max)) {
    s += s.empty() ? "" : " and ";
    s += (r.max_inclusive ? "<= " : "< ") + format_number(r.max) + unit;
  }
  return s;
}

bool in_range(double v, const Range& r) {
  const bool lo = r.min_inclusive ? v >= r.min : v > r.min;
  const bool hi = r.max_inclusive ? v <= r.max : v < r.max;
  return lo && hi;
}

// Text that is not TOML at all: a NUL byte, or bytes that are not valid UTF-8.
bool looks_binary(const std::string& text) {
  if (text.find('\0') != std::string::npos) return true;
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    if (len == 0 || i + len > text.size()) return true;
    for (std::size_t k = 1; k < len; ++k) {
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) return true;
    }
    i += len;
  }
  return false;
}

// The table at a dotted path inside `root`, created on demand.
toml::table& table_at(toml::table& root, std::string_view dotted_prefix) {
  toml::table* t = &root;
  std::string_view rest = dotted_prefix;
  while (!rest.empty()) {
    const auto dot = rest.find('.');
    const std::string part(rest.substr(0, dot));
    rest = dot == std::string_view::npos ? std::string_view{} : rest.substr(dot + 1);
    if (part.empty()) continue;
    auto [it, inserted] = t->insert(part, toml::table{});
    t = it->second.as_table();
  }
  return *t;
}

}  // namespace

// ---------------------------------------------------------------- TomlView

std::string TomlView::path(std::string_view key) const {
  return prefix_ + std::string(key);
}

int TomlView::line_of(std::string_view key) const {
  if (doc_->overridden_.count(path(key))) return 0;
  if (table_) {
    if (const toml::node* n = table_->get(key)) return static_cast<int>(n->source().begin.line);
    return static_cast<int>(table_->source().begin.line);
  }
  return 0;
}

std::string TomlView::file_of(std::string_view key) const {
  if (doc_->overridden_.count(path(key))) return "--set";
  if (table_) {
    if (const toml::node* n = table_->get(key); n && n->source().path) return *n->source().path;
  }
  return doc_->file_;
}

InputLocation TomlView::where(std::string_view key) const {
  return {file_of(key), line_of(key), path(key)};
}

void TomlView::fail(std::string_view key, const std::string& what, const std::string& expected) const {
  throw InputError(where(key), what, expected);
}

bool TomlView::has(std::string_view key) const {
  return table_ && table_->get(key) != nullptr;
}

const toml::node* TomlView::get(std::string_view key) {
  known_.insert(std::string(key));
  return table_ ? table_->get(key) : nullptr;
}

void TomlView::record_number(std::string_view key, double v) {
  if (record_) table_at(doc_->resolved(), prefix_).insert_or_assign(std::string(key), v);
}

double TomlView::number(std::string_view key, Dim dim, std::optional<double> def, Range range) {
  const toml::node* n = get(key);
  double v = 0.0;
  if (!n) {
    if (!def) fail(key, "missing required value", accepted_units(dim));
    v = *def;
  } else if (auto i = n->value_exact<int64_t>(); i && n->is_integer()) {
    v = static_cast<double>(*i);
  } else if (n->is_floating_point()) {
    v = *n->value_exact<double>();
    if (!std::isfinite(v)) fail(key, "value is NaN or infinite", "a finite number");
  } else if (n->is_string()) {
    std::string why;
    auto q = parse_quantity(*n->value_exact<std::string>(), dim, &why);
    if (!q) fail(key, why, accepted_units(dim));
    v = *q;
  } else {
    fail(key, "found " + describe_type(n), accepted_units(dim));
  }
  if (!in_range(v, range)) {
    fail(key,
         "value " + format_number(v) + (si_unit(dim)[0] ? std::string(" ") + si_unit(dim) : "") +
             " is out of range",
         describe_range(range, dim));
  }
  record_number(key, v);
  return v;
}

long TomlView::integer(std::string_view key, std::optional<long> def, long min, long max) {
  const toml::node* n = get(key);
  long v = 0;
  if (!n) {
    if (!def) fail(key, "missing required value", "an integer");
    v = *def;
  } else if (n->is_integer()) {
    v = static_cast<long>(*n->value_exact<int64_t>());
  } else if (n->is_floating_point() && std::floor(*n->value_exact<double>()) == *n->value_exact<double>() &&
             std::abs(*n->value_exact<double>()) < 9e15) {
    v = static_cast<long>(*n->value_exact<double>());
  } else {
    fail(key, "found " + describe_type(n), "an integer");
  }
  if (v < min || v > max) {
    std::string exp = "an integer";
    if (min != std::numeric_limits<long>::min()) exp += " >= " + std::to_string(min);
    if (max != std::numeric_limits<long>::max())
      exp +=
          (min != std::numeric_limits<long>::min() ? " and" : "") + std::string(" <= ") + std::to_string(max);
    fail(key, "value " + std::to_string(v) + " is out of range", exp);
  }
  if (record_) table_at(doc_->resolved(), prefix_).insert_or_assign(std::string(key), int64_t{v});
  return v;
}

std::optional<long> TomlView::integer_or_auto(std::string_view key, long min, long max) {
  const toml::node* n = get(key);
  const std::string expected = "\"auto\" or an integer >= " + std::to_string(min);
  if (n && (n->is_integer() || n->is_floating_point())) return integer(key, std::nullopt, min, max);
  if (n && !n->is_string()) fail(key, "found " + describe_type(n), expected);
  if (n && *n->value_exact<std::string>() != "auto")
    fail(key, "unknown value '" + *n->value_exact<std::string>() + "'", expected);
  if (record_) table_at(doc_->resolved(), prefix_).insert_or_assign(std::string(key), std::string("auto"));
  return std::nullopt;
}

bool TomlView::boolean(std::string_view key, std::optional<bool> def) {
  const toml::node* n = get(key);
  bool v = false;
  if (!n) {
    if (!def) fail(key, "missing required value", "true or false");
    v = *def;
  } else if (n->is_boolean()) {
    v = *n->value_exact<bool>();
  } else {
    fail(key, "found " + describe_type(n), "true or false");
  }
  if (record_) table_at(doc_->resolved(), prefix_).insert_or_assign(std::string(key), v);
  return v;
}

std::string TomlView::string(std::string_view key, std::optional<std::string> def) {
  const toml::node* n = get(key);
  std::string v;
  if (!n) {
    if (!def) fail(key, "missing required value", "a string");
    v = *def;
  } else if (n->is_string()) {
    v = *n->value_exact<std::string>();
  } else {
    fail(key, "found " + describe_type(n), "a string");
  }
  if (record_) table_at(doc_->resolved(), prefix_).insert_or_assign(std::string(key), v);
  return v;
}

std::string TomlView::choice(std::string_view key, std::initializer_list<std::string_view> allowed,
                             std::optional<std::string> def) {
  std::string list;
  std::set<std::string> options;
  for (std::string_view a : allowed) {
    list += (list.empty() ? "one of " : ", ") + std::string(a);
    options.insert(std::string(a));
  }
  const toml::node* n = get(key);
  if (n && !n->is_string()) fail(key, "found " + describe_type(n), list);
  const std::string v = n ? *n->value_exact<std::string>() : def ? *def : std::string{};
  if (!n && !def) fail(key, "missing required value", list);
  if (!options.count(v)) {
    const std::string near = nearest(v, options);
    fail(key, "unknown value '" + v + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?"), list);
  }
  if (record_) table_at(doc_->resolved(), prefix_).insert_or_assign(std::string(key), v);
  return v;
}

std::vector<std::string> TomlView::choices(std::string_view key,
                                           std::initializer_list<std::string_view> allowed,
                                           const std::vector<std::string>& def) {
  std::string list;
  std::set<std::string> options;
  for (std::string_view a : allowed) {
    list += (list.empty() ? "an array of " : ", ") + std::string(a);
    options.insert(std::string(a));
  }
  const toml::node* n = get(key);
  std::vector<std::string> out = def;
  if (n) {
    const toml::array* arr = n->as_array();
    if (!arr) fail(key, "found " + describe_type(n), list);
    out.clear();
    for (const toml::node& e : *arr) {
      if (!e.is_string()) fail(key, "an element is " + describe_type(&e), list);
      const std::string v = *e.value_exact<std::string>();
      if (!options.count(v)) {
        const std::string near = nearest(v, options);
        fail(key, "unknown value '" + v + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?"), list);
      }
      if (std::find(out.begin(), out.end(), v) != out.end()) fail(key, "'" + v + "' is listed twice", list);
      out.push_back(v);
    }
  }
  if (record_) {
    toml::array rec;
    for (const std::string& v : out) rec.push_back(v);
    table_at(doc_->resolved(), prefix_).insert_or_assign(std::string(key), rec);
  }
  return out;
}

std::vector<double> TomlView::numbers(std::string_view key, Dim dim) {
  const toml::node* n = get(key);
  std::vector<double> out;
  if (!n) return out;
  const toml::array* arr = n->as_array();
  if (!arr) fail(key, "found " + describe_type(n), "an array of numbers");
  for (const toml::node& e : *arr) {
    double v = 0.0;
    if (e.is_integer()) {
      v = static_cast<double>(*e.value_exact<int64_t>());
    } else if (e.is_floating_point()) {
      v = *e.value_exact<double>();
    } else if (e.is_string()) {
      std::string why;
      auto q = parse_quantity(*e.value_exact<std::string>(), dim, &why);
      if (!q) fail(key, why, accepted_units(dim));
      v = *q;
    } else {
      fail(key, "an element is " + describe_type(&e), "an array of numbers");
    }
    if (!std::isfinite(v)) fail(key, "an element is NaN or infinite", "finite numbers");
    out.push_back(v);
  }
  if (record_) {
    toml::array rec;
    for (double v : out) rec.push_back(v);
    table_at(doc_->resolved(), prefix_).insert_or_assign(std::string(key), rec);
  }
  return out;
}

Vec2 TomlView::point(std::string_view key, Dim dim, std::optional<Vec2> def) {
  if (!has(key)) {
    known_.insert(std::string(key));
    if (!def) fail(key, "missing required value", "a point [x, y]");
    if (record_) {
      toml::array rec;
      rec.push_back(def->x);
      rec.push_back(def->y);
      table_at(doc_->resolved(), prefix_).insert_or_assign(std::string(key), rec);
    }
    return *def;
  }
  const std::vector<double> v = numbers(key, dim);
  if (v.size() != 2) fail(key, "found " + std::to_string(v.size()) + " coordinates", "a point [x, y]");
  return {v[0], v[1]};
}

std::vector<Vec2> TomlView::points(std::string_view key, Dim dim_x, Dim dim_y) {
  const toml::node* n = get(key);
  std::vector<Vec2> out;
  if (!n) return out;
  const toml::array* arr = n->as_array();
  if (!arr) fail(key, "found " + describe_type(n), "an array of points [[x, y], ...]");
  for (const toml::node& e : *arr) {
    const toml::array* pt = e.as_array();
    if (!pt || pt->size() != 2)
      fail(key, "an element is not a pair [x, y]", "an array of points [[x, y], ...]");
    double xy[2] = {0.0, 0.0};
    for (std::size_t k = 0; k < 2; ++k) {
      const toml::node& c = *pt->get(k);
      if (c.is_integer()) {
        xy[k] = static_cast<double>(*c.value_exact<int64_t>());
      } else if (c.is_floating_point()) {
        xy[k] = *c.value_exact<double>();
      } else if (c.is_string()) {
        const Dim dim = k == 0 ? dim_x : dim_y;
        std::string why;
        auto q = parse_quantity(*c.value_exact<std::string>(), dim, &why);
        if (!q) fail(key, why, accepted_units(dim));
        xy[k] = *q;
      } else {
        fail(key, "a coordinate is " + describe_type(&c), "numbers");
      }
      if (!std::isfinite(xy[k])) fail(key, "a coordinate is NaN or infinite", "finite numbers");
    }
    out.push_back({xy[0], xy[1]});
  }
  if (record_) {
    toml::array rec;
    for (Vec2 v : out) rec.push_back(toml::array{v.x, v.y});
    table_at(doc_->resolved(), prefix_).insert_or_assign(std::string(key), rec);
  }
  return out;
}

TomlView TomlView::table(std::string_view key) {
  const toml::node* n = get(key);
  if (n && !n->is_table()) fail(key, "found " + describe_type(n), "a table [" + path(key) + "]");
  return TomlView(doc_, n ? n->as_table() : nullptr, path(key) + ".", record_);
}

std::vector<TomlView> TomlView::tables(std::string_view key) {
  const toml::node* n = get(key);
  std::vector<TomlView> out;
  if (!n) return out;
  const toml::array* arr = n->as_array();
  if (!arr || !arr->is_array_of_tables())
    fail(key, "found " + describe_type(n), "an array of tables [[" + path(key) + "]]");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    out.push_back(TomlView(doc_, arr->get(i)->as_table(), path(key) + "[" + std::to_string(i) + "].", false));
  }
  return out;
}

void TomlView::finish() const {
  if (!table_) return;
  for (const auto& [k, v] : *table_) {
    const std::string key(k.str());
    if (known_.count(key)) continue;
    const std::string near = nearest(key, known_);
    const bool set = doc_->overridden_.count(path(key)) > 0;
    throw InputError({set               ? std::string("--set")
                      : v.source().path ? *v.source().path
                                        : doc_->file_,
                      set ? 0 : static_cast<int>(k.source().begin.line), path(key)},
                     "unknown key" + (near.empty() ? std::string{} : "; did you mean '" + path(near) + "'?"),
                     known_.empty() ? std::string{"no keys here"} : "a key listed in docs/config.md");
  }
}

// ---------------------------------------------------------------- TomlDocument

TomlDocument::TomlDocument()
    : table_(std::make_unique<toml::table>()), resolved_(std::make_unique<toml::table>()) {}
TomlDocument::TomlDocument(TomlDocument&&) noexcept = default;
TomlDocument& TomlDocument::operator=(TomlDocument&&) noexcept = default;
TomlDocument::~TomlDocument() = default;

TomlDocument TomlDocument::load(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError({path, 0, {}}, "file not found", "a readable TOML file");
  if (fs::is_directory(path, ec)) throw InputError({path, 0, {}}, "is a directory", "a TOML file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, {}}, "cannot be read", "a readable TOML file");
  // Read in bounded chunks: a device such as /dev/zero or /dev/urandom given by mistake never ends, and
  // no input file of Talus comes near this size.
  constexpr std::size_t kMaxBytes = std::size_t{64} << 20;
  std::string text;
  std::vector<char> chunk(std::size_t{1} << 16);
  while (in.read(chunk.data(), static_cast<std::streamsize>(chunk.size())) || in.gcount() > 0) {
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxBytes)
      throw InputError({path, 0, {}}, "is larger than 64 MiB, not an input file", "a TOML file");
  }
  return parse(text, path);
}

namespace {
// `KEY = 4 MPa` (a number and a unit, unquoted) is a TOML syntax error: the hint to write it as a
// string, `KEY = "4 MPa"`, for the line that has one (empty otherwise).
std::string unquoted_unit_hint(const std::string& text, int line) {
  std::istringstream in(text);
  std::string l;
  for (int k = 0; k < line && std::getline(in, l); ++k) {
  }
  static const std::regex kValueWithUnit(
      R"(^\s*([A-Za-z0-9_."-]+)\s*=\s*([-+]?[0-9][0-9_.]*(?:[eE][-+]?[0-9]+)?)\s*([A-Za-z%][A-Za-z0-9/%^*.]*)\s*(#.*)?$)");
  std::smatch m;
  if (line <= 0 || !std::regex_match(l, m, kValueWithUnit)) return {};
  return "; a value with a unit is a string in quotes: " + m[1].str() + " = \"" + m[2].str() + " " +
         m[3].str() + "\"";
}
}  // namespace

TomlDocument TomlDocument::parse(std::string_view text_view, const std::string& name) {
  const std::string text(text_view);
  if (looks_binary(text)) throw InputError({name, 0, {}}, "is a binary file, not TOML text", "a TOML file");
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InputError({name, 0, {}}, "file is empty", "a TOML file");
  }
  TomlDocument doc;
  doc.file_ = name;
  try {
    *doc.table_ = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const int line = static_cast<int>(e.source().begin.line);
    throw InputError({name, line, {}},
                     "TOML syntax error: " + std::string(e.description()) + unquoted_unit_hint(text, line),
                     "valid TOML");
  }
  return doc;
}

void TomlDocument::set_override(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw InputError({"--set", 0, std::string(assignment)}, "not of the form KEY=VALUE", "--set KEY=VALUE");
  }
  const std::string key(assignment.substr(0, eq));
  const std::string value(assignment.substr(eq + 1));
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, "--set " + key);
  } catch (const toml::parse_error&) {
    parsed = toml::parse("v = \"\"", "--set " + key);
    parsed.insert_or_assign("v", value);
  }
  const auto dot = key.rfind('.');
  const std::string parent = dot == std::string::npos ? std::string{} : key.substr(0, dot);
  const std::string leaf = dot == std::string::npos ? key : key.substr(dot + 1);
  toml::table* t = table_.get();
  std::string_view rest = parent;
  while (!rest.empty()) {
    const auto d = rest.find('.');
    const std::string part(rest.substr(0, d));
    rest = d == std::string_view::npos ? std::string_view{} : rest.substr(d + 1);
    auto [it, inserted] = t->insert(part, toml::table{});
    if (!it->second.is_table())
      throw InputError({"--set", 0, key}, "'" + part + "' is not a table", "a dotted key");
    const std::string done(parent.substr(0, parent.size() - rest.size() - (rest.empty() ? 0 : 1)));
    if (inserted) overridden_.insert(done);
    t = it->second.as_table();
  }
  t->insert_or_assign(leaf, *parsed.get("v"));
  overridden_.insert(key);
}

TomlView TomlDocument::root() {
  return TomlView(this, table_.get(), "", true);
}
toml::table& TomlDocument::resolved() {
  return *resolved_;
}

std::string TomlDocument::resolved_toml() const {
  std::ostringstream os;
  os << *resolved_;
  return os.str();
}

std::string nearest(std::string_view word, const std::set<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    // Edit distance in which swapping two neighbouring letters counts as one edit (optimal string
    // alignment): the commonest typo, and with plain Levenshtein "d_mni" is as far from d_max as from
    // d_min. Three rolling rows: the one two back is needed for the swap.
    const std::size_t m = c.size();
    std::vector<std::size_t> two_back(m + 1), prev(m + 1), row(m + 1);
    for (std::size_t j = 0; j <= m; ++j) prev[j] = j;
    for (std::size_t i = 1; i <= word.size(); ++i) {
      row[0] = i;
      for (std::size_t j = 1; j <= m; ++j) {
        const std::size_t cost = word[i - 1] == c[j - 1] ? 0U : 1U;
        row[j] = std::min({prev[j] + 1, row[j - 1] + 1, prev[j - 1] + cost});
        if (i > 1 && j > 1 && word[i - 1] == c[j - 2] && word[i - 2] == c[j - 1])
          row[j] = std::min(row[j], two_back[j - 2] + 1);
      }
      std::swap(two_back, prev);
      std::swap(prev, row);
    }
    if (prev[m] < best_d) {
      best_d = prev[m];
      best = c;
    }
  }
  return best;
}

}  // namespace talus::io
