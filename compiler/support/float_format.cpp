#include "support/float_format.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "support/diagnostics.h"

namespace sdfc {

std::string glsl_float(float value) {
  if (!std::isfinite(value)) throw InternalError("non-finite float reached the GLSL printer");
  char buf[48];
  for (int digits = 1; digits <= 9; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, static_cast<double>(value));
    if (std::strtof(buf, nullptr) == value) break;
  }
  std::string s(buf);
  // A GLSL float literal needs a '.' or an exponent; "3" would be an int.
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string shortest_double(double value) {
  char buf[48];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

}  // namespace sdfc
