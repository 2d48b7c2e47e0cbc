#pragma once
// Field lists of plain state structs. A struct T that checkpoints store lists its members once, in an
// overload next to it,
//   template <MaybeConst<T> S, class F> void fields(S& s, F&& f) { f("name", s.name); ... }
// that calls f(name, member) for every member in declaration order, for a const or a mutable T; the
// checkpoint encoding (io/binary.hpp) and the tests go through that list.
#include <concepts>
#include <type_traits>

namespace talus {

// S is T or const T.
template <class S, class T>
concept MaybeConst = std::same_as<std::remove_const_t<S>, T>;

}  // namespace talus
