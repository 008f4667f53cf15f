#pragma once
// The field tables (holotrack/io/field_table.hpp) over YAML: key lists, reading each field at its node, and
// validation that fails at the node of the field that breaks its rule. Private to src/io.
#include <string>
#include <vector>

#include "holotrack/io/field_table.hpp"
#include "holotrack/io/yaml_reader.hpp"

namespace holotrack::io::detail {

// Every spelling of every field (for check_keys), after the keys `first` (a path's `type`).
template <class S>
std::vector<std::string> keys_of(const FieldTable<S>& table, std::vector<std::string> first = {}) {
  std::vector<std::string> out = std::move(first);
  for (const auto& f : table)
    for (const auto& [name, to_si] : f.spellings()) out.push_back(name);
  return out;
}

template <class S>
std::optional<ScaledNode> find_field(const YamlNode& block, const Field<S>& f) {
  return block.find_unit(f.spellings());
}

// Sets each field of `s` that `block` names (Custom fields are the section's own); errors at the value's node.
template <class S>
void read_fields(const YamlNode& block, const FieldTable<S>& table, const FieldContext& context, S& s) {
  for (const auto& f : table) {
    if (!f.set) continue;
    const auto found = find_field(block, f);
    if (!found) continue;
    const YamlNode& node = found->node;
    switch (f.kind) {
      case FieldKind::Number: f.set(s, node.as_number() * found->to_si); break;
      case FieldKind::Integer:
        f.set(s, node.as_integer(static_cast<long long>(f.range.lo), static_cast<long long>(f.range.hi)));
        break;
      case FieldKind::Flag: f.set(s, node.as_bool()); break;
      case FieldKind::Word: {
        std::vector<std::pair<std::string, std::string>> words;
        for (const auto& w : f.words) words.emplace_back(w, w);
        f.set(s, node.as_enum<std::string>(words));
        break;
      }
      case FieldKind::Gains: {  // one number for all, or a list (its length is the rule's)
        const int size = f.per_joint ? context.dof : context.task_rows;
        const Eigen::VectorXd g =
            node.is_scalar() ? Eigen::VectorXd::Constant(size, node.as_number()) : node.as_vector(-1);
        f.set(s, std::vector<double>(g.data(), g.data() + g.size()));
        break;
      }
      case FieldKind::Custom: break;
    }
  }
}

// Field `f`'s problem fails at its node (at the item, for a list's); a field the block does not name fails at
// "<block>.<key>" on the block's line, as "(the default value)".
template <class S>
[[noreturn]] void fail_field_at(const YamlNode& block, const Field<S>& f, const FieldProblem& p) {
  if (const auto found = find_field(block, f)) {
    if (p.item >= 0 && found->node.is_sequence()) {
      const auto items = found->node.items();
      if (p.item < static_cast<int>(items.size())) items[static_cast<std::size_t>(p.item)].fail(p.message);
    }
    found->node.fail(p.message);
  }
  block.renamed(block.key() + "." + f.si_key()).fail(p.message + " (the default value)");
}

// The first field that breaks its rule fails at its node (fail_field_at).
template <class S>
void validate_fields_at(const YamlNode& block, const FieldTable<S>& table, const S& s, const FieldContext& context) {
  if (const auto problem = first_problem(table, s, context)) fail_field_at(block, *problem->first, problem->second);
}

// Field by field in table order: a required one missing fails as "missing key"; each is read, then checked, so the
// first error is the first field's in the table whether it is unreadable or out of range.
template <class S>
void read_checked_fields(const YamlNode& block, const FieldTable<S>& table, const FieldContext& context, S& s) {
  for (const auto& f : table) {
    if (!f.set) continue;                       // Custom: the section's own, with its presence
    if (f.required && !find_field(block, f)) {  // throws: missing key
      if (f.units.empty()) block.child(f.key);
      block.child_unit(f.spellings());
    }
    read_fields(block, FieldTable<S>{f}, context, s);
    if (const auto problem = field_problem(f, s, context)) fail_field_at(block, f, *problem);
  }
}

}  // namespace holotrack::io::detail
