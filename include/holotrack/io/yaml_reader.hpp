#pragma once
// Located, typed reads of a YAML document (the scenario loader's building block). Every value knows its
// file, 1-based line and dotted key, so each failure is one holotrack::Error "file:line: key: expected X, got Y".
// Values set by an override carry no line of the file; their errors name the override instead.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "holotrack/error.hpp"

namespace holotrack::io {

// A number or a simple expression of numbers and pi: 0.5, -pi/3, 3*pi/4, 2*(pi/8) + 1e-3, 1.5e-2.
// Operators + - * / and parentheses; nullopt when the text is not of that form. May be inf (1/0, 1e999).
std::optional<double> parse_expression(std::string_view text);

// The known word nearest to `word` by edit distance, or empty when none is close (at most 1/3 of the letters).
std::string nearest_word(const std::string& word, const std::vector<std::string>& known);

// A parsed file plus the overrides applied to it (each override's node, and its "key=value" text).
struct YamlDocument {
  std::string source;
  YAML::Node root;
  std::vector<std::pair<YAML::Node, std::string>> overridden;
};

// Throws holotrack::Error for an unreadable file or a YAML syntax error (with its line).
YamlDocument parse_yaml_file(const std::string& path);

// Sets each dotted key to its value (parsed as YAML) before the document is read. A numeric segment indexes a
// sequence (methods.0.alpha); another segment on a sequence picks the item whose `name` (or, lacking one,
// `type`) equals it (methods.sqp.alpha). Missing mapping keys are created, so a key the schema does not know is
// refused later, as any unknown key, with the override named. Setting a key with a unit suffix removes its
// other-unit sibling (task.period_s never collides; offset_m replaces offset_mm). Throws holotrack::Error.
void apply_overrides(YamlDocument& doc, const std::vector<std::pair<std::string, std::string>>& overrides);

// Alternative spellings of one quantity and the factor from each to SI: {{"offset_m", 1.0}, {"offset_mm", 1e-3}}.
using UnitKeys = std::vector<std::pair<std::string, double>>;
UnitKeys length_keys(const std::string& base);  // base_m, base_mm
UnitKeys angle_keys(const std::string& base);   // base_rad, base_deg
std::vector<std::string> names_of(const UnitKeys& keys);

struct ScaledNode;

class YamlNode {
 public:
  static YamlNode root(const YamlDocument& doc);

  const std::string& key() const { return key_; }  // dotted, e.g. "methods.sqp.alpha", "start.q_rad[3]"
  int line() const { return line_; }               // 1-based, 0 when unknown (set by an override)
  const std::string& source() const { return doc_->source; }
  const YamlDocument& document() const { return *doc_; }
  ErrorLocation where() const { return {doc_->source, line_, key_}; }
  // Throws holotrack::Error at this node; when the node came from an override, the message names it.
  [[noreturn]] void fail(const std::string& message) const;
  // This node under another key name (for errors of derived quantities, e.g. a renamed block).
  YamlNode renamed(std::string key) const;

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }
  bool is_null() const { return !node_.IsDefined() || node_.IsNull(); }
  const YAML::Node& yaml() const { return node_; }

  // Mappings. check_keys refuses keys outside `known` (suggesting the nearest) and keys given twice.
  void expect_map() const;
  void check_keys(const std::vector<std::string>& known) const;
  std::optional<YamlNode> find(const std::string& name) const;
  YamlNode child(const std::string& name) const;  // required
  // At most one of the spellings may be present (error naming both otherwise); the node and its SI factor.
  std::optional<ScaledNode> find_unit(const UnitKeys& spellings) const;
  ScaledNode child_unit(const UnitKeys& spellings) const;  // required

  // Sequences: the items, keyed "key[1]", "key[2]", ... (1-based, as joint numbers are).
  std::vector<YamlNode> items() const;
  // The items of a sequence of mappings, keyed "key.<name>" when the item has a scalar `name`, else "key[i]".
  std::vector<YamlNode> named_items() const;

  // Scalars.
  std::string as_string() const;
  double as_number() const;  // finite, numbers or parse_expression forms
  bool as_bool() const;
  long long as_integer(long long min, long long max) const;
  // A sequence of numbers, each times `scale`; exactly `size` values unless size < 0 (then at least one).
  Eigen::VectorXd as_vector(int size, double scale = 1.0) const;
  // One of the given words; the error lists them.
  template <class Enum>
  Enum as_enum(const std::vector<std::pair<std::string, Enum>>& words) const {
    const std::string text = as_string();
    for (const auto& [word, value] : words)
      if (word == text) return value;
    std::vector<std::string> names;
    for (const auto& w : words) names.push_back(w.first);
    fail_word(text, names);
  }

 private:
  YamlNode(const YamlDocument* doc, YAML::Node node, std::string key, int line, std::string override_text);
  YamlNode make_child(const YAML::Node* key_node, const YAML::Node& value, std::string key) const;
  [[noreturn]] void fail_word(const std::string& text, const std::vector<std::string>& words) const;
  std::string describe() const;  // "'text'", "a mapping", "a sequence", "nothing"

  const YamlDocument* doc_;
  YAML::Node node_;
  std::string key_;
  int line_;
  std::string override_text_;  // "key=value" when this node (or an ancestor) was set by an override
};

// A value and the factor that converts it to SI (the spelling of its key chose it).
struct ScaledNode {
  YamlNode node;
  double to_si;
};

}  // namespace holotrack::io
