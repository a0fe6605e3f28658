#pragma once
#include <string>

namespace sdfc {
// The shortest decimal spelling of a float that reads back as the same float, written as a valid
// GLSL float literal ("1.0", "0.1", "1e+30", "-2.5"). Nine significant digits always round-trip;
// shorter spellings are tried first so the output stays readable.
std::string glsl_float(float value);
// The shortest round-trip spelling of a double, for messages, IR dumps and JSON: positional for
// decimal exponents from -7 to 20 ("1000", "1000000", "0.001", "-2.5"), otherwise digits and a bare
// exponent ("1e39", "1e-300"); "0", "-0", "nan", "inf", "-inf" for the special values.
std::string shortest_double(double value);
}  // namespace sdfc
