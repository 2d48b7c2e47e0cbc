// docs/config.md lists exactly the keys the case loader reads.
#include <gtest/gtest.h>

#include <toml++/toml.h>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "io/case_config.hpp"

namespace {

std::set<std::string> documented_keys() {
  std::ifstream in(TALUS_DOCS "/config.md");
  std::set<std::string> keys;
  std::string line;
  const std::regex row("^\\| `([A-Za-z0-9_.]+)` \\|");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, row)) keys.insert(m[1]);
  }
  return keys;
}

void flatten(const toml::table& t, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix + std::string(k.str());
    if (const toml::table* sub = v.as_table()) {
      flatten(*sub, key + ".", out);
    } else {
      out.insert(key);
    }
  }
}

}  // namespace

TEST(ConfigDoc, EveryKeyReadIsDocumentedAndEveryDocumentedKeyIsRead) {
  // Cases that take the conditional branches too (a gradation, the biaxial test's keys), so every key is
  // read by one of them.
  std::set<std::string> read;
  for (const char* text :
       {"[sample]\ndistribution = \"gradation\"\ngradation = [[0.002, 0], [0.004, 100]]\n",
        "[test]\nkind = \"biaxial\"\n", "[test]\nkind = \"biaxial\"\nboundary = \"membrane\"\n"}) {
    flatten(toml::parse(talus::io::load_case_text(text, "case.toml", {}).resolved_toml), "", read);
  }
  const std::set<std::string> doc = documented_keys();
  ASSERT_GT(doc.size(), 20U);
  for (const std::string& k : read) EXPECT_TRUE(doc.count(k)) << k << " is read but not in docs/config.md";
  for (const std::string& k : doc) EXPECT_TRUE(read.count(k)) << k << " is in docs/config.md but not read";
}
