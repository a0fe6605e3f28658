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
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value < 0 ? "-inf" : "inf";
  if (value == 0.0) return std::signbit(value) ? "-0" : "0";
  // The fewest significant digits that read back as the same double ...
  char buf[48];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*e", digits - 1, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  // ... "-d.ddde+XX" taken apart into sign, digits and decimal exponent ...
  std::string text(buf);
  std::string sign = text[0] == '-' ? "-" : "";
  if (!sign.empty()) text.erase(0, 1);
  std::size_t e_at = text.find('e');
  int exponent = std::atoi(text.c_str() + e_at + 1);
  std::string digits;
  for (std::size_t i = 0; i < e_at; ++i)
    if (text[i] != '.') digits += text[i];
  // ... and written positionally for exponents from -7 to 20 ("1000", "0.001", "1000000"), else as
  // digits and a bare exponent ("1e21", "1.5e-8", "3.4028234663852886e38").
  if (exponent >= -7 && exponent < 21) {
    if (exponent < 0) return sign + "0." + std::string(static_cast<std::size_t>(-exponent - 1), '0') + digits;
    auto whole = static_cast<std::size_t>(exponent) + 1;
    if (digits.size() <= whole) return sign + digits + std::string(whole - digits.size(), '0');
    return sign + digits.substr(0, whole) + "." + digits.substr(whole);
  }
  return sign + digits.substr(0, 1) + (digits.size() > 1 ? "." + digits.substr(1) : "") + "e" + std::to_string(exponent);
}

}  // namespace sdfc
