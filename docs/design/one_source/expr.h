#pragma once
// A tracing scalar for the one-source prototype (issue 27): running a kind's templated CPU body on
// `Expr` records it as GLSL, one SSA temporary per operation. Not part of the build.
//
// What a C++ `if`/`?:` on a traced comparison does is the hard part. Two ways are tried:
//  - Paths (`Mode::Paths`): `ExprBool`'s explicit operator bool answers from a decision list, and
//    the body is run once per combination of answers; the runs are merged into an if/else tree
//    (shared prefixes once, each branch's tail on its own). Bodies run unchanged.
//  - Structured (`Mode::Structured`): operator bool throws; bodies say select_(c, a, b) for a
//    ternary and branch_(c, then, else) for an early return (select.h). Bodies must be edited.
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "eval/kinds_cpu.h"
#include "support/float_format.h"

namespace onesource {

enum class Mode { Paths, Structured };

// The statements of one run of a body: each line with the number of path decisions taken before it
// (Paths) and its block depth (Structured).
struct Line {
  std::size_t decisions;
  int depth;
  std::string text;
};

struct Recorder {
  Mode mode = Mode::Structured;
  std::vector<Line> lines;
  int depth = 1;
  int next_temp = 0;
  std::map<std::string, std::string> known;  // expression text -> the temporary holding it (CSE)
  // Paths: the answers to give, the answers given and the conditions asked, in order.
  std::vector<bool> forced, taken;
  std::vector<std::string> conditions;
  std::string result;  // the returned temporary's name

  std::string temp(const std::string& type, const std::string& rhs) {
    auto it = known.find(rhs);
    if (it != known.end()) return it->second;
    std::string name = "t" + std::to_string(next_temp++);
    lines.push_back({taken.size(), depth, type + " " + name + " = " + rhs + ";"});
    known[rhs] = name;
    return name;
  }
};
inline Recorder* rec = nullptr;

struct ExprBool {
  std::string text;
  explicit operator bool() const {
    if (rec->mode == Mode::Structured) throw std::logic_error("a C++ branch on a traced value: " + text);
    const std::size_t i = rec->taken.size();
    const bool answer = i < rec->forced.size() ? rec->forced[i] : true;
    rec->taken.push_back(answer);
    rec->conditions.push_back(text);
    return answer;
  }
};

struct Expr {
  std::string s;  // a temporary, a parameter's component or a literal
  Expr() : s("0.0") {}
  // Explicit, so that no float silently becomes a literal: T(0) and lit<T>(v) construct.
  explicit Expr(int v) : s(sdfc::glsl_float(static_cast<float>(v))) {}
  explicit Expr(float v) : s(sdfc::glsl_float(v)) {}
  static Expr named(std::string n) {
    Expr e;
    e.s = std::move(n);
    return e;
  }
  bool is_literal() const { return !s.empty() && (s[0] == '-' || (s[0] >= '0' && s[0] <= '9')); }
};

inline Expr op(const std::string& rhs) { return Expr::named(rec->temp("float", rhs)); }
inline Expr operator+(Expr a, Expr b) { return op(a.s + " + " + b.s); }
inline Expr operator-(Expr a, Expr b) { return op(a.s + " - " + b.s); }
inline Expr operator*(Expr a, Expr b) { return op(a.s + " * " + b.s); }
inline Expr operator/(Expr a, Expr b) { return op(a.s + " / " + b.s); }
inline Expr operator-(Expr a) {
  if (a.is_literal()) return Expr::named(a.s[0] == '-' ? a.s.substr(1) : "-" + a.s);  // a literal's sign folds
  return op("-" + a.s);
}
inline Expr& operator+=(Expr& a, Expr b) { return a = a + b; }
inline Expr& operator-=(Expr& a, Expr b) { return a = a - b; }
inline Expr& operator*=(Expr& a, Expr b) { return a = a * b; }
inline ExprBool operator<(Expr a, Expr b) { return {a.s + " < " + b.s}; }
inline ExprBool operator>(Expr a, Expr b) { return {a.s + " > " + b.s}; }
inline ExprBool operator<=(Expr a, Expr b) { return {a.s + " <= " + b.s}; }
inline ExprBool operator>=(Expr a, Expr b) { return {a.s + " >= " + b.s}; }
// No short circuit: both sides are pure, already-computed values.
inline ExprBool operator&&(ExprBool a, ExprBool b) { return {"(" + a.text + ") && (" + b.text + ")"}; }
inline ExprBool operator||(ExprBool a, ExprBool b) { return {"(" + a.text + ") || (" + b.text + ")"}; }
inline ExprBool operator!(ExprBool a) { return {"!(" + a.text + ")"}; }

// GLSL built-ins, found by argument-dependent lookup from the templates in sdfc::cpu (a non-template
// beats cpu's templates): min_/max_/clamp_ are GLSL's by definition (eval/math.h), length and dot are
// the built-ins the hand-written helpers call, so their rounding is the shader's either way.
inline Expr min_(Expr a, Expr b) { return op("min(" + a.s + ", " + b.s + ")"); }
inline Expr max_(Expr a, Expr b) { return op("max(" + a.s + ", " + b.s + ")"); }
inline Expr clamp_(Expr x, Expr lo, Expr hi) { return op("clamp(" + x.s + ", " + lo.s + ", " + hi.s + ")"); }
inline Expr clamp(Expr x, Expr lo, Expr hi) { return clamp_(x, lo, hi); }
inline Expr sqrt_(Expr a) { return op("sqrt(" + a.s + ")"); }
inline Expr abs_(Expr a) { return op("abs(" + a.s + ")"); }
inline Expr floor_(Expr a) { return op("floor(" + a.s + ")"); }

// A vector of three traced components: "p" itself where they are p.x, p.y, p.z of one vector.
inline std::string vec_text(const std::vector<std::string>& c) {
  static const char* sw = "xyzw";
  const std::size_t dot = c[0].rfind(".x");
  if (dot != std::string::npos && dot + 2 == c[0].size()) {
    const std::string base = c[0].substr(0, dot);
    bool same = true;
    for (std::size_t i = 1; i < c.size(); ++i) same = same && c[i] == base + "." + sw[i];
    if (same) return base;
  }
  std::string t = "vec" + std::to_string(c.size()) + "(";
  for (std::size_t i = 0; i < c.size(); ++i) t += (i ? ", " : "") + c[i];
  return t + ")";
}
inline std::string vec_text(const sdfc::cpu::V3<Expr>& v) { return vec_text({v.x.s, v.y.s, v.z.s}); }
inline std::string vec_text(const sdfc::cpu::V2<Expr>& v) { return vec_text({v.x.s, v.y.s}); }
inline Expr length(sdfc::cpu::V3<Expr> v) { return op("length(" + vec_text(v) + ")"); }
inline Expr length(sdfc::cpu::V2<Expr> v) { return op("length(" + vec_text(v) + ")"); }
inline Expr dot(sdfc::cpu::V3<Expr> a, sdfc::cpu::V3<Expr> b) { return op("dot(" + vec_text(a) + ", " + vec_text(b) + ")"); }
inline Expr dot(sdfc::cpu::V2<Expr> a, sdfc::cpu::V2<Expr> b) { return op("dot(" + vec_text(a) + ", " + vec_text(b) + ")"); }

// The structured forms (select.h's bodies). On float they are the ternary and the if they replace.
inline Expr select_(ExprBool c, Expr a, Expr b) { return op(c.text + " ? " + a.s + " : " + b.s); }
inline Expr branch_(ExprBool c, const std::function<Expr()>& then_body, const std::function<Expr()>& else_body) {
  const std::string name = "t" + std::to_string(rec->next_temp++);
  rec->lines.push_back({rec->taken.size(), rec->depth, "float " + name + ";"});
  auto arm = [&](const std::string& head, const std::function<Expr()>& body) {
    rec->lines.push_back({rec->taken.size(), rec->depth, head});
    const auto saved = rec->known;  // a temporary of one arm is not in scope after it
    ++rec->depth;
    const Expr r = body();
    rec->lines.push_back({rec->taken.size(), rec->depth, name + " = " + r.s + ";"});
    --rec->depth;
    rec->known = saved;
  };
  arm("if (" + c.text + ") {", then_body);
  arm("} else {", else_body);
  rec->lines.push_back({rec->taken.size(), rec->depth, "}"});
  return Expr::named(name);
}

}  // namespace onesource

// lit<Expr>(v) rounds v to float first, as the shader's literals are.
template <> struct sdfc::ScalarOf<onesource::Expr> { using type = float; };
