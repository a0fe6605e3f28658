#pragma once
// The operators the value types that carry more than a number share (Dual: the gradient; Coloured:
// the colour): compound assignment through the type's own arithmetic, and comparisons of the value
// alone, so that min, max and every branch pick the side the plain evaluation picks. A type opts in
// with a specialization of kComparesByValue.
namespace sdfc {

template <typename T> inline constexpr bool kComparesByValue = false;
template <typename T> concept ComparesByValue = kComparesByValue<T>;

template <ComparesByValue T> T& operator+=(T& a, const T& b) { return a = a + b; }
template <ComparesByValue T> T& operator-=(T& a, const T& b) { return a = a - b; }
template <ComparesByValue T> T& operator*=(T& a, const T& b) { return a = a * b; }
template <ComparesByValue T> T& operator/=(T& a, const T& b) { return a = a / b; }
template <ComparesByValue T> bool operator<(const T& a, const T& b) { return a.v < b.v; }
template <ComparesByValue T> bool operator>(const T& a, const T& b) { return a.v > b.v; }
template <ComparesByValue T> bool operator<=(const T& a, const T& b) { return a.v <= b.v; }
template <ComparesByValue T> bool operator>=(const T& a, const T& b) { return a.v >= b.v; }
template <ComparesByValue T> bool operator==(const T& a, const T& b) { return a.v == b.v; }

}  // namespace sdfc
