#pragma once
// Errors that reach the user. InputError: bad input (exit status 2), printed as one line
//   talus: error: FILE:LINE: KEY: what is wrong (expected ...)
// with the parts that apply. RunError: a failure while running (exit status 1).
#include <stdexcept>
#include <string>

namespace talus {

struct InputLocation {
  std::string file;  // empty when not from a file (e.g. a --set override names "--set")
  int line = 0;      // 0 when unknown
  std::string key;   // dotted config key, empty when not about one key
};

class InputError : public std::runtime_error {
 public:
  InputError(InputLocation where, const std::string& what_wrong, const std::string& expected = {})
      : std::runtime_error(compose(where, what_wrong, expected)), where_(std::move(where)) {}
  const InputLocation& where() const { return where_; }

 private:
  static std::string compose(const InputLocation& w, const std::string& what_wrong,
                             const std::string& expected) {
    std::string s;
    if (!w.file.empty()) s += w.file + (w.line > 0 ? ":" + std::to_string(w.line) : std::string{}) + ": ";
    if (!w.key.empty()) s += w.key + ": ";
    s += what_wrong;
    if (!expected.empty()) s += " (expected " + expected + ")";
    return s;
  }
  InputLocation where_;
};

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace talus
