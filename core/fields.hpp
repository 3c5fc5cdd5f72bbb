#pragma once
/// Field lists: a struct's members named once, for the code that walks every member (checkpoint writer and
/// reader, size checks, copies), so that a member cannot be forgotten by one of them.
///
///   struct BodyState {
///     std::vector<Vec3> position, velocity;
///     static constexpr auto fields() { return std::tuple{field("position", &BodyState::position),
///                                                        field("velocity", &BodyState::velocity)}; }
///   };
///   static_assert(covers_struct<BodyState>(), "a member of BodyState is not in fields()");
///   for_each_field(state, [](const char* name, auto& array) { ... });
///
/// covers_struct() holds iff the list's member sizes add up to the struct's size: for a struct without padding
/// (e.g. only std::vector members) that means every member is listed, once.
#include <cstddef>
#include <tuple>
#include <utility>

namespace talus {

/// A named member of Owner of type T.
template <class Owner, class T>
struct Field {
  using type = T;
  const char* name;
  T Owner::*member;
};

template <class Owner, class T>
constexpr Field<Owner, T> field(const char* name, T Owner::*member) {
  return {name, member};
}

/// Calls f(name, owner.*member) for every field of Owner::fields(), in list order (`owner` may be const).
template <class Owner, class F>
void for_each_field(Owner& owner, F&& f) {
  std::apply([&](const auto&... fl) { (f(fl.name, owner.*(fl.member)), ...); }, std::remove_const_t<Owner>::fields());
}

/// Calls f(name, a.*member, b.*member) for every field of Owner::fields() of two objects.
template <class A, class B, class F>
void for_each_field_pair(A& a, B& b, F&& f) {
  std::apply([&](const auto&... fl) { (f(fl.name, a.*(fl.member), b.*(fl.member)), ...); },
             std::remove_const_t<A>::fields());
}

/// The sum of the sizes of the types of Owner::fields().
template <class Owner>
constexpr std::size_t fields_size() {
  return std::apply(
      [](const auto&... fl) { return (std::size_t{0} + ... + sizeof(typename std::decay_t<decltype(fl)>::type)); },
      Owner::fields());
}

/// True if Owner::fields() lists members whose sizes add up to sizeof(Owner) (see above).
template <class Owner>
constexpr bool covers_struct() {
  return fields_size<Owner>() == sizeof(Owner);
}

}  // namespace talus
