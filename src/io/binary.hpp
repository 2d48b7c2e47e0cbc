#pragma once
// A little binary encoding for checkpoints: values of trivially copyable types as their bytes (this
// machine's layout: a checkpoint is read back by the same build), vectors and strings with their length.
// The reader checks every length against what is left and throws RunError on a short or corrupt buffer.
//
// A state struct lists its fields once, in a fields(s, f) overload next to it that calls f(name, member)
// for each member in order (for a const or a mutable s); put_fields and get_fields write and read any such
// struct member by member through that list: nested lists recursively, strings and vectors with their
// length, a vector of pairs as the vector of the firsts and then the vector of the seconds, a vector of
// structs with field lists as its length and then each element's fields, an optional as a flag and then
// its value, anything else as its bytes.
#include <concepts>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace talus::io {

// A visitor that accepts any member: the probe of HasFields (a named type, not a lambda, which clang does
// not accept in a concept's requirement).
struct AnyField {
  template <class M>
  void operator()(const char*, M&) const {}
};

// A type with a field list (found by argument-dependent lookup).
template <class T>
concept HasFields = requires(T& t) {
  fields(t, AnyField{});
};

template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};
template <class T>
struct IsPair : std::false_type {};
template <class A, class B>
struct IsPair<std::pair<A, B>> : std::true_type {};
template <class T>
struct IsVectorOfFields : std::false_type {};
template <class T>
requires HasFields<T>
struct IsVectorOfFields<std::vector<T>> : std::true_type {
};
template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};
template <class T>
struct IsVectorOfPairs : std::false_type {};
template <class A, class B>
struct IsVectorOfPairs<std::vector<std::pair<A, B>>> : std::true_type {};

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
  // Any value, a struct through its field list (see above).
  template <class T>
  void put_fields(const T& v) {
    if constexpr (HasFields<const T>) {
      fields(v, [this](const char*, const auto& m) { put_fields(m); });
    } else if constexpr (std::is_same_v<T, std::string>) {
      put_string(v);
    } else if constexpr (IsVectorOfPairs<T>::value) {
      std::vector<typename T::value_type::first_type> firsts;
      std::vector<typename T::value_type::second_type> seconds;
      for (const auto& [a, b] : v) firsts.push_back(a), seconds.push_back(b);
      put_vector(firsts);
      put_vector(seconds);
    } else if constexpr (IsVectorOfFields<T>::value) {
      put<std::uint64_t>(v.size());
      for (const auto& e : v) put_fields(e);
    } else if constexpr (IsVector<T>::value) {
      put_vector(v);
    } else if constexpr (IsOptional<T>::value) {
      put(v.has_value());
      if (v) put_fields(*v);
    } else {
      put(v);
    }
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
  // Any value, a struct through its field list (see above).
  template <class T>
  void get_fields(T& v) {
    if constexpr (HasFields<T>) {
      fields(v, [this](const char*, auto& m) { get_fields(m); });
    } else if constexpr (std::is_same_v<T, std::string>) {
      v = get_string();
    } else if constexpr (IsVectorOfPairs<T>::value) {
      const auto firsts = get_vector<typename T::value_type::first_type>();
      const auto seconds = get_vector<typename T::value_type::second_type>();
      if (firsts.size() != seconds.size()) fail();
      v.clear();
      for (std::size_t k = 0; k < firsts.size(); ++k) v.emplace_back(firsts[k], seconds[k]);
    } else if constexpr (IsVectorOfFields<T>::value) {
      const auto n = get<std::uint64_t>();
      if (n > left_) fail();  // each element takes at least a byte
      v.assign(n, typename T::value_type{});
      for (auto& e : v) get_fields(e);
    } else if constexpr (IsVector<T>::value) {
      v = get_vector<typename T::value_type>();
    } else if constexpr (IsOptional<T>::value) {
      v.reset();
      if (get<bool>()) {
        v.emplace();
        get_fields(*v);
      }
    } else {
      v = get<T>();
    }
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
