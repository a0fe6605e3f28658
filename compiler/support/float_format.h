#pragma once
#include <string>

namespace sdfc {
// The shortest decimal spelling of a float that reads back as the same float, written as a valid
// GLSL float literal ("1.0", "0.1", "1e+30", "-2.5"). Nine significant digits always round-trip;
// shorter spellings are tried first so the output stays readable.
std::string glsl_float(float value);
// The same shortest round-trip spelling for a double, for IR dumps and JSON.
std::string shortest_double(double value);
}  // namespace sdfc
