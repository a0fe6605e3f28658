#pragma once
// What a kind file includes: the catalogue's types, the CPU math, and the adapters that turn a
// kind's per-point code into the batch hooks of catalogue/kind_body.h in every precision.
//
// A kind file (docs: compiler/kinds/README.md) holds, side by side, for each kind it defines:
//   SDFC_KIND(Id, "op", number)        its stable id (CMake collects these lines into kind_ids.h)
//   template <> NodeKind define_kind<KindId::Id>()
//                                      its entry: fields, limits, docs, exactness, bounds and
//                                      Lipschitz rules, tolerance hook, CPU body, GLSL body.
// The CPU body is a struct with static member templates over the value type T:
//   Leaf: distance(const Args<T>&) returns a per-point function V3<T> -> T;
//   Map:  to_child(const Args<T>&) returns V3<T> -> V3<T> (or (V3<T>, T& carry) -> V3<T>), and/or
//         from_child(const Args<T>&) returns (V3<T> p, T child) -> T (or (p, carry, child) -> T);
//   Fold: combine(const Args<T>&) returns (T value, T child) -> T.
// Fields are read by name once per batch (args.f("radius")); the returned function runs per point.
#include <tuple>
#include <type_traits>
#include <utility>

#include "catalogue/catalogue.h"
#include "kinds/common.h"

namespace sdfc {

// One specialization per kind, in its kind file; kinds/table.cpp calls each (a kind without one
// does not link).
template <KindId K> NodeKind define_kind();

namespace kinds_detail {

template <typename K, typename T> void leaf_batch(const Args<T>& a, const cpu::V3<T>* p, std::size_t n, T* out) {
  const auto f = K::template distance<T>(a);
  for (std::size_t i = 0; i < n; ++i) out[i] = f(p[i]);
}

template <typename K, typename T> void to_child_batch(const Args<T>& a, const cpu::V3<T>* p, std::size_t n, cpu::V3<T>* q, T* carry) {
  const auto f = K::template to_child<T>(a);
  for (std::size_t i = 0; i < n; ++i) {
    if constexpr (std::is_invocable_v<decltype(f), cpu::V3<T>, T&>) q[i] = f(p[i], carry[i]);
    else q[i] = f(p[i]);
  }
}

template <typename K, typename T> void from_child_batch(const Args<T>& a, const cpu::V3<T>* p, std::size_t n, const T* carry, T* out) {
  const auto f = K::template from_child<T>(a);
  for (std::size_t i = 0; i < n; ++i) {
    if constexpr (std::is_invocable_v<decltype(f), cpu::V3<T>, T, T>) out[i] = f(p[i], carry[i], out[i]);
    else out[i] = f(p[i], out[i]);
  }
}

template <typename K, typename T> void combine_batch(const Args<T>& a, std::size_t n, const std::uint32_t* at, const T* d, T* out) {
  const auto f = K::template combine<T>(a);
  if (!at) {
    for (std::size_t j = 0; j < n; ++j) out[j] = f(out[j], d[j]);
  } else {
    for (std::size_t j = 0; j < n; ++j) out[at[j]] = f(out[at[j]], d[j]);
  }
}

// A leaf written as a plain function fn(p, field...) with its fields' names, in its parameters'
// order: each field is read by name (a float or a vec3, as the parameter is) once per batch.
template <typename T, typename A> A read_field(const Args<T>& a, const char* name) {
  if constexpr (std::is_same_v<A, T>) return a.f(name);
  else return a.v3(name);
}
template <typename K, typename T, typename... A, std::size_t... I>
auto bind_fields(const Args<T>& a, T (*)(cpu::V3<T>, A...), std::index_sequence<I...>) {
  static_assert(sizeof...(A) == K::fields.size(), "a leaf's fields name each parameter after p");
  return [v = std::tuple<A...>(read_field<T, A>(a, K::fields[I])...)](cpu::V3<T> p) { return K::template fn<T>(p, std::get<I>(v)...); };
}
template <typename K, typename T> void fields_leaf_batch(const Args<T>& a, const cpu::V3<T>* p, std::size_t n, T* out) {
  const auto f = bind_fields<K, T>(a, K::template fn<T>, std::make_index_sequence<K::fields.size()>{});
  for (std::size_t i = 0; i < n; ++i) out[i] = f(p[i]);
}

template <typename K> constexpr bool has_to_child = requires(const Args<float>& a) { K::template to_child<float>(a); };
template <typename K> constexpr bool has_from_child = requires(const Args<float>& a) { K::template from_child<float>(a); };

template <typename K, typename T> void fill(CpuHooks<T>& h) {
  if constexpr (requires(const Args<T>& a) { K::template distance<T>(a); }) h.leaf = &leaf_batch<K, T>;
  if constexpr (requires { K::fields; K::template fn<T>; }) h.leaf = &fields_leaf_batch<K, T>;
  if constexpr (has_to_child<K>) h.to_child = &to_child_batch<K, T>;
  if constexpr (has_from_child<K>) h.from_child = &from_child_batch<K, T>;
  if constexpr (requires(const Args<T>& a) { K::template combine<T>(a); }) h.combine = &combine_batch<K, T>;
}

}  // namespace kinds_detail

// The CPU body of kind code K in every precision.
template <typename K> CpuBody cpu_body(Form form) {
  CpuBody b;
  b.form = form;
  kinds_detail::fill<K>(b.f32);
  kinds_detail::fill<K>(b.f64);
  kinds_detail::fill<K>(b.dual32);
  kinds_detail::fill<K>(b.dual64);
  kinds_detail::fill<K>(b.colour32);
  kinds_detail::fill<K>(b.colour64);
  return b;
}

// A GLSL body that calls the kind's helper with the point and every arg.
inline GlslBody glsl_call(std::string helper, std::vector<HelperSource> helpers) {
  GlslBody g;
  g.helpers = std::move(helpers);
  g.call = std::move(helper);
  return g;
}
inline GlslBody glsl_emit(GlslEmit emit, std::vector<HelperSource> helpers = {}) {
  GlslBody g;
  g.helpers = std::move(helpers);
  g.emit = emit;
  return g;
}

// Field specs and ranges the kinds share (kinds/fields.cpp says why each range is what it is).
namespace fields {
extern const Range kNonNegative, kPositive, kAny, kScaleFactor, kSizeRatio, kCorner, kColour, kPeriod;
FieldSpec flt(std::string name, Range r, std::string doc);
FieldSpec flt_opt(std::string name, double def, Range r, std::string doc);
FieldSpec vec(std::string name, Range r, std::string doc);
FieldSpec vec_opt(std::string name, std::vector<double> def, Range r, std::string doc);
FieldSpec aperture(std::string name, std::string doc);
FieldSpec child();
FieldSpec children(std::size_t min);
FieldSpec kernel();
FieldSpec blend_k();
}  // namespace fields

}  // namespace sdfc

// A kind file's declaration of a kind: CMake reads these lines (compiler/catalogue/CMakeLists.txt)
// into the KindId enum; here each checks that the enum it was built from agrees.
#define SDFC_KIND(id, name, number) \
  static_assert(static_cast<int>(::sdfc::KindId::id) == (number), "kind_ids.h is stale: reconfigure")
