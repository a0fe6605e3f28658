#include "catalogue/catalogue.h"

#include "support/diagnostics.h"
#include "support/float_format.h"

namespace sdfc {

const char* category_name(Category c) {
  switch (c) {
    case Category::Primitive: return "primitive";
    case Category::Boolean: return "boolean";
    case Category::SmoothBlend: return "smooth blend";
    case Category::Transform: return "transform";
    case Category::DistanceOffset: return "distance offset";
    case Category::Fold: return "fold";
    case Category::Instances: return "instances";
    case Category::Iterate: return "iteration";
    case Category::Colour: return "colour";
  }
  return "?";
}

const char* field_type_name(FieldType t) {
  switch (t) {
    case FieldType::Float: return "float";
    case FieldType::Vec3: return "vec3";
    case FieldType::Count: return "count";
    case FieldType::CountVec3: return "count vec3";
    case FieldType::Axes: return "axes";
    case FieldType::Enum: return "enum";
    case FieldType::Node: return "node";
    case FieldType::NodeList: return "node list";
    case FieldType::ArrayParam: return "vec3_array param";
  }
  return "?";
}

const char* exactness_name(Exactness e) {
  switch (e) {
    case Exactness::Exact: return "exact";
    case Exactness::Bound: return "bound";
    case Exactness::ExactIfChildrenExact: return "exact if children are";
    case Exactness::Scaled: return "scaled";
  }
  return "?";
}

const char* factor_placement_name(FactorPlacement p) {
  switch (p) {
    case FactorPlacement::Keeps: return "keeps";
    case FactorPlacement::PassesThrough: return "passes through";
    case FactorPlacement::DividesEach: return "divides each child";
  }
  return "?";
}

std::string Range::describe() const {
  bool lo = min != -std::numeric_limits<double>::infinity();
  bool hi = max != std::numeric_limits<double>::infinity();
  std::string s;
  if (lo) s += std::string(min_open ? "> " : ">= ") + shortest_double(min);
  if (lo && hi) s += " and ";
  if (hi) s += "<= " + shortest_double(max);
  if (zero_or_at_least > 0) s = "0 or >= " + shortest_double(zero_or_at_least) + (hi ? " and <= " + shortest_double(max) : "");
  return s.empty() ? "any finite float" : "must be " + s;
}

std::string NodeKind::limit_text(const FieldLimit& l) const {
  std::string lhs = l.magnitude ? "|" + l.field + "|" : l.field;
  const FieldSpec* only = l.limits.size() == 1 ? field(l.limits[0]) : nullptr;
  if (only && only->type == FieldType::Float) return lhs + " <= " + l.limits[0];
  std::string all;
  for (const auto& name : l.limits) all += (all.empty() ? "" : ", ") + name;
  return lhs + " <= min(" + all + ")";
}

const FieldSpec* NodeKind::field(const std::string& name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

const std::vector<std::string>& kernel_names() {
  static const std::vector<std::string> names = {"quadratic", "cubic", "exponential"};
  return names;
}

// Args: a kind body's fields by name (catalogue/kind_body.h).
template <typename T>
const std::vector<typename Args<T>::S>& Args<T>::values(std::string_view name) const {
  for (std::size_t i = 0; i < kind_->ir_args.size(); ++i)
    if (kind_->ir_args[i] == name) {
      if (i >= values_.size()) throw InternalError(kind_->op + "'s optional arg " + std::string(name) + " was read but not given");
      return *values_[i];
    }
  throw InternalError(kind_->op + " has no arg named " + std::string(name));
}
template <typename T> std::int32_t Args<T>::attr(std::string_view name) const {
  for (std::size_t i = 0; i < kind_->ir_attrs.size(); ++i)
    if (kind_->ir_attrs[i] == name) return (*attrs_)[i];
  throw InternalError(kind_->op + " has no attr named " + std::string(name));
}
template class Args<float>;
template class Args<double>;
template class Args<Dual<float>>;
template class Args<Dual<double>>;
template class Args<Coloured<float>>;
template class Args<Coloured<double>>;

const char* form_name(Form f) {
  switch (f) {
    case Form::Leaf: return "leaf";
    case Form::Map: return "map";
    case Form::Fold: return "fold";
    case Form::Instances: return "instances";
    case Form::Expanded: return "expanded";
  }
  return "?";
}

template <> const CpuHooks<float>& CpuBody::hooks<float>() const { return f32; }
template <> const CpuHooks<double>& CpuBody::hooks<double>() const { return f64; }
template <> const CpuHooks<Dual<float>>& CpuBody::hooks<Dual<float>>() const { return dual32; }
template <> const CpuHooks<Dual<double>>& CpuBody::hooks<Dual<double>>() const { return dual64; }
template <> const CpuHooks<Coloured<float>>& CpuBody::hooks<Coloured<float>>() const { return colour32; }
template <> const CpuHooks<Coloured<double>>& CpuBody::hooks<Coloured<double>>() const { return colour64; }

namespace {
template <typename T> bool form_complete(Form form, const CpuHooks<T>& h) {
  switch (form) {
    case Form::Leaf: return h.leaf && !h.to_child && !h.from_child && !h.combine;
    case Form::Map: return !h.leaf && (h.to_child || h.from_child) && !h.combine;
    case Form::Fold: return !h.leaf && !h.to_child && !h.from_child && h.combine;
    case Form::Instances:
    case Form::Expanded: return !h.leaf && !h.to_child && !h.from_child && !h.combine;
  }
  return false;
}
}  // namespace

bool CpuBody::complete() const {
  return form_complete(form, f32) && form_complete(form, f64) && form_complete(form, dual32) && form_complete(form, dual64) &&
         form_complete(form, colour32) && form_complete(form, colour64);
}

void tolerance_keeps_point(ToleranceSite& s, std::size_t child_count) {
  s.maps_point = false;
  for (std::size_t i = 0; i < child_count; ++i) s.branch(i, s.q);
}

}  // namespace sdfc
