#pragma once
// A little binary encoding for checkpoints: values of trivially copyable types as their bytes (this
// machine's layout: a checkpoint is read back by the same build), vectors and strings with their length.
// The reader checks every length against what is left and throws RunError on a short or corrupt buffer.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.hpp"

namespace talus::io {

class BinaryWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* b = reinterpret_cast<const char*>(&v);
    buf_.append(b, sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    if (!v.empty()) buf_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    buf_.append(s);
  }
  const std::string& bytes() const { return buf_; }

 private:
  std::string buf_;
};

class BinaryReader {
 public:
  BinaryReader(const char* data, std::size_t size, std::string what)
      : p_(data), left_(size), what_(std::move(what)) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, p_, sizeof(T));
    advance(sizeof(T));
    return v;
  }
  template <class T>
  std::vector<T> get_vector() {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto n = get<std::uint64_t>();
    if (n > left_ / (sizeof(T) ? sizeof(T) : 1)) fail();
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), p_, n * sizeof(T));
    advance(n * sizeof(T));
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s(p_, n);
    advance(n);
    return s;
  }
  bool done() const { return left_ == 0; }

 private:
  void need(std::size_t n) const {
    if (n > left_) fail();
  }
  void advance(std::size_t n) {
    p_ += n;
    left_ -= n;
  }
  [[noreturn]] void fail() const { throw RunError(what_ + ": truncated or corrupt data"); }
  const char* p_;
  std::size_t left_;
  std::string what_;
};

}  // namespace talus::io
