// docs/scenario.md's schema tables from the field tables (include/holotrack/io/schema_markdown.hpp).
#include "holotrack/io/schema_markdown.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "holotrack/control/settings_fields.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/task/constraint_fields.hpp"
#include "holotrack/task/obstacle_fields.hpp"
#include "holotrack/task/path_fields.hpp"
#include "holotrack/task/remote_centre_fields.hpp"
#include "holotrack/task/task_fields.hpp"

namespace holotrack::io {
namespace {

std::string join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string out;
  for (const auto& p : parts)
    if (!p.empty()) out += (out.empty() ? "" : separator) + p;
  return out;
}

template <class S>
std::string key_text(const Field<S>& f) {
  if (f.units.empty()) return "`" + f.key + "`";
  std::string out = "`" + f.key + f.units.front().suffix + "`";
  for (std::size_t i = 1; i < f.units.size(); ++i) out += " / `" + f.units[i].suffix + "`";
  return out;
}

template <class S>
std::string unit_text(const Field<S>& f) {
  switch (f.kind) {
    case FieldKind::Word: {
      std::vector<std::string> words;
      for (const auto& w : f.words) words.push_back("`" + w + "`");
      return join(words, " \\| ");
    }
    case FieldKind::Flag: return "bool";
    case FieldKind::Integer: return "integer " + f.range.text();
    case FieldKind::Gains: return join({f.unit, f.per_joint ? "n values" : "3 or 6 values", f.range.text()}, ", ");
    case FieldKind::Custom: return f.unit;
    case FieldKind::Number: break;
  }
  std::string unit = f.unit;
  if (!f.units.empty()) {
    std::vector<std::string> names;
    for (const auto& u : f.units) names.push_back(u.suffix.substr(1));
    unit = join(names, " / ");
  }
  return join({unit, f.range.text()}, ", ");
}

std::string value_text(const FieldValue& v) {
  if (const auto* x = std::get_if<double>(&v)) return format_field_number(*x);
  if (const auto* n = std::get_if<long long>(&v)) return std::to_string(*n);
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "`true`" : "`false`";
  if (const auto* w = std::get_if<std::string>(&v)) return "`" + *w + "`";
  std::vector<std::string> items;
  for (const double x : std::get<std::vector<double>>(v)) items.push_back(format_field_number(x));
  return "`[" + join(items, ", ") + "]`";
}

template <class S>
std::string table_text(const FieldTable<S>& table) {
  const S defaults{};
  std::string out = "| key | unit | default | meaning |\n|---|---|---|---|\n";
  for (const auto& f : table) {
    const std::string def = f.required                ? ""
                            : !f.default_text.empty() ? f.default_text
                            : f.get                   ? value_text(f.get(defaults))
                                                      : "";
    out += "| " + key_text(f) + " | " + unit_text(f) + " | " + def + " | " + f.meaning + " |\n";
  }
  return out;
}

}  // namespace

std::vector<std::string> schema_table_names() {
  return {"task",
          "trajectory_sinusoids",
          "trajectory_sinusoid_terms",
          "trajectory_waypoints",
          "orientation_sinusoids",
          "orientation_sinusoid_terms",
          "orientation_waypoints",
          "remote_centre",
          "constraint_vd",
          "obstacles",
          "plant",
          "kc",
          "qp",
          "sqp",
          "sqp_objective"};
}

std::string schema_table(const std::string& name) {
  if (name == "task") return table_text(task::task_fields());
  using task::PathQuantity;
  if (name == "trajectory_sinusoids") return table_text(task::sinusoid_path_fields(PathQuantity::Position));
  if (name == "trajectory_sinusoid_terms") return table_text(task::sinusoid_term_fields(PathQuantity::Position));
  if (name == "trajectory_waypoints") return table_text(task::waypoint_path_fields(PathQuantity::Position));
  if (name == "orientation_sinusoids") return table_text(task::sinusoid_path_fields(PathQuantity::Angles));
  if (name == "orientation_sinusoid_terms") return table_text(task::sinusoid_term_fields(PathQuantity::Angles));
  if (name == "orientation_waypoints") return table_text(task::waypoint_path_fields(PathQuantity::Angles));
  if (name == "remote_centre") return table_text(task::remote_centre_fields());
  if (name == "constraint_vd") return table_text(task::constraint_velocity_fields());
  if (name == "obstacles") return table_text(task::obstacle_fields());
  if (name == "plant") return table_text(PlantSpec::fields());
  if (name == "kc") return table_text(control::kc_fields());
  if (name == "qp") return table_text(control::qp_fields());
  if (name == "sqp") return table_text(control::sqp_fields());
  if (name == "sqp_objective") return table_text(control::sqp_objective_fields());
  throw std::out_of_range("no schema table '" + name + "'");
}

std::string with_schema_tables(const std::string& markdown, const std::string& source) {
  std::istringstream in(markdown);
  std::string out, line, open_name;
  int number = 0, open_line = 0;
  const std::string begin = "<!-- schema:", end = "<!-- /schema -->";
  while (std::getline(in, line)) {
    ++number;
    if (!open_name.empty()) {
      if (line != end) continue;  // the old table: replaced
      out += schema_table(open_name) + line + "\n";
      open_name.clear();
      continue;
    }
    out += line + "\n";
    if (line.rfind(begin, 0) == 0 && line.size() > begin.size() + 4 && line.substr(line.size() - 4) == " -->") {
      open_name = line.substr(begin.size(), line.size() - begin.size() - 4);
      open_line = number;
      const auto names = schema_table_names();
      if (std::find(names.begin(), names.end(), open_name) == names.end())
        throw Error({source, number, ""},
                    "unknown schema table '" + open_name + "'; expected one of: " + join(names, ", "));
    }
  }
  if (!open_name.empty()) throw Error({source, open_line, ""}, "expected '" + end + "' after this line, got none");
  if (!markdown.empty() && markdown.back() != '\n' && !out.empty()) out.pop_back();
  return out;
}

}  // namespace holotrack::io
