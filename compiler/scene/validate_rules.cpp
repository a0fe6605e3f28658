// Rules between the fields of one node: the kind's forms and limits (catalogue.h), and the rules of
// single kinds (a rotation axis, a plane normal, instance colours, an iterate's scale). Apart from
// validate_fields.cpp because they run once a node's fields are all read, on the values found.
#include <algorithm>
#include <cmath>

#include "scene/validate_internal.h"
#include "support/float_format.h"

namespace sdfc::validation {

bool Validator::literal_zero_vec(const FieldValue& f) {
  if (f.scalars.size() != 3) return false;
  for (const auto& s : f.scalars)
    if (s.param >= 0 || s.literal != 0.0) return false;
  return true;
}

// The smallest and largest value a scalar can take: a literal, a static param's default, or a
// uniform param's [min, max] (component-wise for components of a vec3 param).
std::pair<double, double> Validator::bounds(const Scalar& s) const {
  if (s.param < 0) return {s.literal, s.literal};
  const Param& p = scene_.params[static_cast<std::size_t>(s.param)];
  std::size_t c = s.component < 0 ? 0 : static_cast<std::size_t>(s.component);
  if (p.is_static) return {p.default_value[c], p.default_value[c]};
  return {p.min[c], p.max[c]};
}

// Rules that involve more than one field of a node.
void Validator::check_node(const SceneNode& n) {
  auto idx = [&](const std::string& name) {
    return static_cast<std::size_t>(n.kind->field(name) - n.kind->fields.data());
  };
  // The kind's forms (catalogue.h): exactly one set of fields, whole.
  if (!n.kind->forms.empty()) {
    auto quoted_and = [](const std::vector<std::string>& form) {
      std::string out;
      for (std::size_t i = 0; i < form.size(); ++i) out += (i ? " and " : "") + in_quotes(form[i]);
      return out;
    };
    std::size_t touched = 0;
    const std::vector<std::string>* partial = nullptr;
    for (const auto& form : n.kind->forms) {
      std::size_t given = 0;
      for (const auto& f : form) given += n.fields[idx(f)].present ? 1 : 0;
      if (given) ++touched;
      if (given && given < form.size()) partial = &form;
    }
    if (touched != 1) {
      std::string all;
      for (std::size_t i = 0; i < n.kind->forms.size(); ++i) all += (i ? ", or " : "") + quoted_and(n.kind->forms[i]);
      sink_.error(n.pointer, n.kind->op + " needs either " + all,
                  n.kind->forms.size() == 2 ? "one of the two forms, not both"
                                            : "exactly one of the " + std::to_string(n.kind->forms.size()) + " forms");
      return;
    }
    if (partial) {
      std::string has, lacks;  // the first given and the first missing field of the form
      for (const auto& f : *partial) {
        std::string& slot = n.fields[idx(f)].present ? has : lacks;
        if (slot.empty()) slot = f;
      }
      sink_.error(n.pointer, n.kind->op + " has " + in_quotes(has) + " without " + in_quotes(lacks), "give " + quoted_and(*partial));
      return;
    }
  }
  // The kind's limits between fields (catalogue.h, FieldLimit), for every value the params involved
  // can take.
  for (const FieldLimit& l : n.kind->limits) {
    const auto& lhs = n.fields[idx(l.field)].scalars;
    if (lhs.size() != 1) continue;  // the field's own error was reported
    auto [lo, hi] = bounds(lhs[0]);
    double largest = l.magnitude ? std::max(std::fabs(lo), std::fabs(hi)) : hi;
    double smallest = INFINITY;
    std::string which;
    for (const auto& name : l.limits)
      for (const auto& s : n.fields[idx(name)].scalars)
        if (bounds(s).first < smallest) smallest = bounds(s).first, which = name;
    if (!(largest > smallest)) continue;
    sink_.error(pointer_join(n.pointer, l.field),
                (l.magnitude ? "|" + l.field + "| " : l.field + " ") + (lhs[0].param < 0 ? "" : "(up to) ") +
                    shortest_double(largest) + " is larger than " +
                    (n.fields[idx(which)].scalars.size() == 3 ? "the smallest component of " : "") + which + ", " +
                    shortest_double(smallest),
                n.kind->limit_text(l) + ", for every value of the params involved");
  }
  switch (n.kind->id) {
    case KindId::Rotate: {
      bool axis = n.fields[idx("axis")].present;
      if (axis && literal_zero_vec(n.fields[idx("axis")]))
        sink_.error(pointer_join(n.pointer, "axis"), "rotation axis is zero", "a non-zero vector");
      break;
    }
    case KindId::Instances: {
      const FieldValue& colors = n.fields[idx("colors")];
      const int positions = n.fields[idx("positions")].array_param;
      if (colors.array_param >= 0 && positions >= 0) check_instance_colours(n, positions, colors.array_param);
      break;
    }
    case KindId::Plane:
      if (literal_zero_vec(n.fields[idx("normal")]))
        sink_.error(pointer_join(n.pointer, "normal"), "plane normal is zero", "a non-zero vector");
      break;
    case KindId::Iterate: {
      const auto& count = n.fields[idx("count")].scalars;
      const auto& scale = n.fields[idx("scale")].scalars;
      if (count.size() == 1 && scale.size() == 1 && scale[0].param < 0) {
        double c = count[0].param < 0 ? count[0].literal : scene_.params[static_cast<std::size_t>(count[0].param)].default_value[0];
        double smallest_or_largest = c > 1 ? std::pow(scale[0].literal, c - 1) : 1.0;
        if (smallest_or_largest < 1e-6 || smallest_or_largest > 1e6)
          sink_.error(pointer_join(n.pointer, "scale"),
                      "scale " + shortest_double(scale[0].literal) + " to the power count - 1 is " + shortest_double(smallest_or_largest),
                      "scale^(count-1) within [1e-6, 1e6], like a scale factor");
      }
      break;
    }
    default: break;
  }
}

// An instances node's colours (copy i takes colour i mod their count): at least one, each
// component in [0, 1] for every value the param can take.
void Validator::check_instance_colours(const SceneNode& n, int, int colours) {
  const Param& col = scene_.params[static_cast<std::size_t>(colours)];
  const std::string ptr = pointer_join(n.pointer, "colors");
  if (col.is_static && col.default_value.empty()) {
    sink_.error(ptr, "colors " + in_quotes(col.name) + " holds no colour", "at least one colour: copy i takes colour i mod their count");
    return;
  }
  for (std::size_t c = 0; c < 3; ++c) {
    double lo = col.min[c], hi = col.max[c];
    if (col.is_static) {  // the values themselves
      if (col.default_value.empty()) continue;
      lo = INFINITY, hi = -INFINITY;
      for (std::size_t i = c; i < col.default_value.size(); i += 3)
        lo = std::min(lo, col.default_value[i]), hi = std::max(hi, col.default_value[i]);
    }
    if (!(lo >= 0 && hi <= 1)) {
      sink_.error(ptr,
                  "colors " + in_quotes(col.name) + " can take " + "xyz"[c] + " components in [" + shortest_double(lo) + ", " +
                      shortest_double(hi) + "]",
                  "colour components within [0, 1]: a static param whose values are, or a param with \"min\" and \"max\" within [0, 1]");
      return;
    }
  }
}

}  // namespace sdfc::validation
