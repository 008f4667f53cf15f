#pragma once
// One table per settings struct: each scalar setting once, with its YAML key, the member it sets, the unit
// spellings the reader accepts, its rule, and a one-line meaning; the default is read from a default-constructed
// struct. The struct's validate(), the scenario reader (key checks, reads, errors at the YAML node), summary.json's
// `settings` and docs/scenario.md's schema tables (holotrack schema) all iterate the table.
// Free of YAML: the control layer validates its structs with it (docs/scenario.md, "Adding a scenario key").
#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace holotrack::io {

// A field's value as the reader, the summary and the docs see it.
using FieldValue = std::variant<double, long long, bool, std::string, std::vector<double>>;

// The sizes a rule may depend on: the task's rows (3 or 6) and the chain's joints.
struct FieldContext {
  int task_rows = 3;
  int dof = 7;
};

// A rule's failure: the message ("expected ..., got ...") and, for a list, the 0-based item it is about.
struct FieldProblem {
  std::string message;
  int item = -1;
};

// The closed or open interval a number must lie in (either end may be infinite), and how an error says it.
struct Range {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  bool lo_open = false, hi_open = false;
  std::string expected;  // "a gain > 0": the error says "expected <expected>, got <value>"
  bool contains(double x) const {
    return std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  std::string text() const;  // "> 0", ">= 0", "in [0, 1]", "in (0, 1)", "" (docs)
  // "expected <expected>, got <x>" when x lies outside; nullopt inside.
  std::optional<std::string> problem(double x) const;
};
Range any_finite(std::string expected);    // (-inf, inf)
Range positive(std::string expected);      // > 0
Range non_negative(std::string expected);  // >= 0
Range closed(double lo, double hi, std::string expected);
Range open(double lo, double hi, std::string expected);

// Unit spellings of one quantity: the key is base + suffix; to_si converts the written value.
struct UnitSpelling {
  std::string suffix;
  double to_si;
};
std::vector<UnitSpelling> length_units();  // _m, _mm
std::vector<UnitSpelling> angle_units();   // _rad, _deg

enum class FieldKind {
  Number,   // a double (in SI after the unit spelling's factor)
  Integer,  // an integer in the range
  Flag,     // true | false
  Word,     // one of `words` (an enum)
  Gains,    // numbers, one per task row or joint; one number stands for all
  Custom    // read by the section's own code (a mapping, a list of names, a path); listed for keys and docs
};

// One setting of struct S.
template <class S>
struct Field {
  std::string key;  // the YAML key; with `units`, the base the suffixes are appended to
  FieldKind kind = FieldKind::Number;
  std::vector<UnitSpelling> units;          // empty: `key` as written, in `unit`
  std::string unit;                         // docs: "1/s", "rad", "s" (empty: none); with `units`, the SI one
  Range range;                              // Number, Integer, and each of Gains
  std::vector<std::string> words;           // Word
  bool per_joint = false;                   // Gains: one per joint (else one per task row); empty is the default
  std::string meaning;                      // one line, for the docs
  std::string default_text;                 // docs: overrides the default read from S{} (e.g. "from `bandwidth_hz`")
  bool required = false;                    // the key must be given (docs: no default); S{}'s value is a placeholder
  std::function<FieldValue(const S&)> get;  // null for Custom
  std::function<void(S&, const FieldValue&)> set;                                  // null for Custom
  std::function<std::optional<FieldProblem>(const S&, const FieldContext&)> rule;  // extra or Custom rule

  // The spellings the reader accepts, the SI one first.
  std::vector<std::pair<std::string, double>> spellings() const {
    if (units.empty()) return {{key, 1.0}};
    std::vector<std::pair<std::string, double>> out;
    for (const auto& u : units) out.emplace_back(key + u.suffix, u.to_si);
    return out;
  }
  std::string si_key() const { return spellings().front().first; }
};

template <class S>
using FieldTable = std::vector<Field<S>>;

// The shortest text that reads back to x ("0.05", "1e-10", "2.5").
std::string format_field_number(double x);

// How field `f` of `s` breaks its rule (range, gains' count, extra rule); nullopt when it does not.
template <class S>
std::optional<FieldProblem> field_problem(const Field<S>& f, const S& s, const FieldContext& context) {
  if (f.get) {
    const FieldValue v = f.get(s);
    if (const auto* x = std::get_if<double>(&v))
      if (auto message = f.range.problem(*x)) return FieldProblem{std::move(*message)};
    if (const auto* n = std::get_if<long long>(&v); n && !f.range.contains(static_cast<double>(*n)))
      return FieldProblem{"expected " + f.range.expected + ", got " + std::to_string(*n)};
    if (const auto* g = std::get_if<std::vector<double>>(&v); g && f.kind == FieldKind::Gains) {
      const auto size = static_cast<std::size_t>(f.per_joint ? context.dof : context.task_rows);
      if (g->size() != size && !(f.per_joint && g->empty()))
        return FieldProblem{"expected " + std::to_string(size) + " gains (one per " +
                            (f.per_joint ? "joint" : "task row") + "), got " + std::to_string(g->size())};
      for (std::size_t i = 0; i < g->size(); ++i)
        if (auto message = f.range.problem((*g)[i])) return FieldProblem{std::move(*message), static_cast<int>(i)};
    }
  }
  if (f.rule) return f.rule(s, context);
  return std::nullopt;
}

// The first field of `s` that breaks its rule (in table order), with that field.
template <class S>
std::optional<std::pair<const Field<S>*, FieldProblem>> first_problem(const FieldTable<S>& table, const S& s,
                                                                      const FieldContext& context) {
  for (const auto& f : table)
    if (auto problem = field_problem(f, s, context)) return std::pair{&f, std::move(*problem)};
  return std::nullopt;
}

// Throws holotrack::Error at "<prefix>.<key>" (no line) for the first field that breaks its rule.
[[noreturn]] void throw_field_problem(const std::string& source, const std::string& prefix, const std::string& key,
                                      const std::string& message);
template <class S>
void validate_fields(const FieldTable<S>& table, const S& s, const FieldContext& context, const std::string& source,
                     const std::string& prefix) {
  if (const auto p = first_problem(table, s, context))
    throw_field_problem(source, prefix, p->first->si_key(), p->second.message);
}

// Field makers: a member of S and what it means. `units` empty: the key as written.
template <class S, class T>
Field<S> number_field(std::string key, T S::*member, Range range, std::string unit, std::string meaning,
                      std::vector<UnitSpelling> units = {}) {
  Field<S> f;
  f.key = std::move(key), f.kind = FieldKind::Number, f.units = std::move(units), f.unit = std::move(unit);
  f.range = std::move(range), f.meaning = std::move(meaning);
  f.get = [member](const S& s) { return FieldValue(static_cast<double>(s.*member)); };
  f.set = [member](S& s, const FieldValue& v) { s.*member = static_cast<T>(std::get<double>(v)); };
  return f;
}

// An optional number: unset means "derived elsewhere" (default_text says from what); rules and the summary see
// `unset_value` for it.
template <class S>
Field<S> optional_number_field(std::string key, std::optional<double> S::*member, double unset_value, Range range,
                               std::string unit, std::string default_text, std::string meaning) {
  Field<S> f;
  f.key = std::move(key), f.kind = FieldKind::Number, f.unit = std::move(unit), f.range = std::move(range);
  f.default_text = std::move(default_text), f.meaning = std::move(meaning);
  f.get = [member, unset_value](const S& s) { return FieldValue((s.*member).value_or(unset_value)); };
  f.set = [member](S& s, const FieldValue& v) { s.*member = std::get<double>(v); };
  return f;
}

template <class S, class T>
Field<S> integer_field(std::string key, T S::*member, double lo, double hi, std::string expected, std::string meaning) {
  Field<S> f;
  f.key = std::move(key), f.kind = FieldKind::Integer, f.range = closed(lo, hi, std::move(expected));
  f.meaning = std::move(meaning);
  f.get = [member](const S& s) { return FieldValue(static_cast<long long>(s.*member)); };
  f.set = [member](S& s, const FieldValue& v) { s.*member = static_cast<T>(std::get<long long>(v)); };
  return f;
}

template <class S>
Field<S> flag_field(std::string key, bool S::*member, std::string meaning) {
  Field<S> f;
  f.key = std::move(key), f.kind = FieldKind::Flag, f.meaning = std::move(meaning);
  f.get = [member](const S& s) { return FieldValue(s.*member); };
  f.set = [member](S& s, const FieldValue& v) { s.*member = std::get<bool>(v); };
  return f;
}

template <class S, class E>
Field<S> word_field(std::string key, E S::*member, std::vector<std::pair<std::string, E>> words, std::string meaning) {
  Field<S> f;
  f.key = std::move(key), f.kind = FieldKind::Word, f.meaning = std::move(meaning);
  for (const auto& w : words) f.words.push_back(w.first);
  f.get = [member, words](const S& s) {
    for (const auto& [word, value] : words)
      if (value == s.*member) return FieldValue(word);
    return FieldValue(std::string("?"));
  };
  f.set = [member, words](S& s, const FieldValue& v) {
    for (const auto& [word, value] : words)
      if (word == std::get<std::string>(v)) s.*member = value;
  };
  return f;
}

template <class S>
Field<S> gains_field(std::string key, Eigen::VectorXd S::*member, bool per_joint, Range range, std::string unit,
                     std::string meaning) {
  Field<S> f;
  f.key = std::move(key), f.kind = FieldKind::Gains, f.per_joint = per_joint, f.range = std::move(range);
  f.unit = std::move(unit), f.meaning = std::move(meaning);
  f.get = [member](const S& s) {
    const Eigen::VectorXd& g = s.*member;
    return FieldValue(std::vector<double>(g.data(), g.data() + g.size()));
  };
  f.set = [member](S& s, const FieldValue& v) {
    const auto& g = std::get<std::vector<double>>(v);
    s.*member = Eigen::Map<const Eigen::VectorXd>(g.data(), static_cast<Eigen::Index>(g.size()));
  };
  return f;
}

template <class S>
Field<S> custom_field(std::string key, std::string unit, std::string default_text, std::string meaning,
                      std::function<std::optional<FieldProblem>(const S&, const FieldContext&)> rule = {}) {
  Field<S> f;
  f.key = std::move(key), f.kind = FieldKind::Custom, f.unit = std::move(unit);
  f.default_text = std::move(default_text), f.meaning = std::move(meaning), f.rule = std::move(rule);
  return f;
}

// `f` as a key that must be given (the docs show no default).
template <class S>
Field<S> required(Field<S> f) {
  f.required = true;
  return f;
}

// `f` spelled key + each unit's suffix (for a Custom field: the key check and the docs).
template <class S>
Field<S> spelled(Field<S> f, std::vector<UnitSpelling> units) {
  f.units = std::move(units);
  return f;
}

}  // namespace holotrack::io
