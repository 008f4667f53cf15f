#include "holotrack/io/yaml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

namespace holotrack::io {
namespace {

// Recursive descent over: expr = term {(+|-) term}; term = factor {(*|/) factor};
// factor = (+|-) factor | number | pi | ( expr ).
class ExpressionParser {
 public:
  explicit ExpressionParser(std::string_view text) : s_(text) {}

  std::optional<double> parse() {
    const auto value = expression();
    skip_space();
    if (!value || pos_ != s_.size()) return std::nullopt;
    return value;
  }

 private:
  void skip_space() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;
  }
  bool accept(char c) {
    skip_space();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  std::optional<double> expression() {
    auto left = term();
    while (left) {
      if (accept('+')) {
        const auto right = term();
        if (!right) return std::nullopt;
        *left += *right;
      } else if (accept('-')) {
        const auto right = term();
        if (!right) return std::nullopt;
        *left -= *right;
      } else {
        break;
      }
    }
    return left;
  }
  std::optional<double> term() {
    auto left = factor();
    while (left) {
      if (accept('*')) {
        const auto right = factor();
        if (!right) return std::nullopt;
        *left *= *right;
      } else if (accept('/')) {
        const auto right = factor();
        if (!right) return std::nullopt;
        *left /= *right;
      } else {
        break;
      }
    }
    return left;
  }
  std::optional<double> factor() {
    if (++depth_ > 64) return std::nullopt;  // absurd nesting
    std::optional<double> out;
    if (accept('-')) {
      out = factor();
      if (out) out = -*out;
    } else if (accept('+')) {
      out = factor();
    } else if (accept('(')) {
      out = expression();
      if (out && !accept(')')) out = std::nullopt;
    } else {
      skip_space();
      if (s_.substr(pos_, 2) == "pi") {
        pos_ += 2;
        out = std::numbers::pi;
      } else {
        out = number();
      }
    }
    --depth_;
    return out;
  }
  // digits [. digits] [e [+-] digits], at least one digit in the mantissa.
  std::optional<double> number() {
    const std::size_t start = pos_;
    std::size_t digits = 0;
    while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_, ++digits;
    if (pos_ < s_.size() && s_[pos_] == '.') {
      ++pos_;
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_, ++digits;
    }
    if (digits == 0) return std::nullopt;
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      std::size_t p = pos_ + 1;
      if (p < s_.size() && (s_[p] == '+' || s_[p] == '-')) ++p;
      std::size_t exp_digits = 0;
      while (p < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p]))) ++p, ++exp_digits;
      if (exp_digits == 0) return std::nullopt;
      pos_ = p;
    }
    double value = 0.0;
    const auto [end, ec] = std::from_chars(s_.data() + start, s_.data() + pos_, value);
    if (ec == std::errc::result_out_of_range) {
      // Overflow is infinite (refused later as non-finite); underflow is zero.
      const bool negative_exponent =
          std::string_view(s_.data() + start, pos_ - start).find("e-") != std::string_view::npos ||
          std::string_view(s_.data() + start, pos_ - start).find("E-") != std::string_view::npos;
      return negative_exponent ? 0.0 : HUGE_VAL;
    }
    if (ec != std::errc() || end != s_.data() + pos_) return std::nullopt;
    return value;
  }

  std::string_view s_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

// Optimal string alignment distance: insertions, deletions, substitutions and swaps of neighbours ("aplha").
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

int mark_line(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() || mark.line < 0 ? 0 : mark.line + 1;
}

std::string join(const std::vector<std::string>& words, const std::string& separator = ", ") {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : separator) + w;
  return out;
}

}  // namespace

std::optional<double> parse_expression(std::string_view text) { return ExpressionParser(text).parse(); }

std::string nearest_word(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(1, word.size() / 3) + 1;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(word, k);
    if (d < best_distance) best_distance = d, best = k;
  }
  return best;
}

YamlDocument parse_yaml_file(const std::string& path) {
  std::ifstream in(path);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error({path, 0, ""}, "no such file");
  if (!in || std::filesystem::is_directory(path, ec)) throw Error({path, 0, ""}, "cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  YamlDocument doc;
  doc.source = path;
  try {
    doc.root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw Error({path, e.mark.is_null() ? 0 : e.mark.line + 1, ""}, "YAML syntax error: " + e.msg);
  }
  return doc;
}

UnitKeys length_keys(const std::string& base) { return {{base + "_m", 1.0}, {base + "_mm", 1e-3}}; }
UnitKeys angle_keys(const std::string& base) {
  return {{base + "_rad", 1.0}, {base + "_deg", std::numbers::pi / 180.0}};
}
std::vector<std::string> names_of(const UnitKeys& keys) {
  std::vector<std::string> names;
  for (const auto& k : keys) names.push_back(k.first);
  return names;
}

YamlNode::YamlNode(const YamlDocument* doc, YAML::Node node, std::string key, int line, std::string override_text)
    : doc_(doc), node_(std::move(node)), key_(std::move(key)), line_(line), override_text_(std::move(override_text)) {}

YamlNode YamlNode::root(const YamlDocument& doc) { return YamlNode(&doc, doc.root, "", 1, ""); }

YamlNode YamlNode::renamed(std::string key) const {
  YamlNode copy = *this;
  copy.key_ = std::move(key);
  return copy;
}

YamlNode YamlNode::make_child(const YAML::Node* key_node, const YAML::Node& value, std::string key) const {
  std::string text = override_text_;
  bool own_override = false;
  for (const auto& [node, override_text] : doc_->overridden)
    if (value.is(node)) text = override_text, own_override = true;
  // The line of the key in the file (0 for a key an override created); inside an override's value the marks
  // are those of the override text, not of the file, so there is no line.
  int line = 0;
  if (override_text_.empty()) {
    if (key_node)
      line = mark_line(*key_node);
    else if (!own_override)
      line = mark_line(value);
  }
  return YamlNode(doc_, value, std::move(key), line, std::move(text));
}

void YamlNode::fail(const std::string& message) const {
  throw Error(where(), override_text_.empty() ? message : message + " (set by override '" + override_text_ + "')");
}

std::string YamlNode::describe() const {
  if (is_null()) return "nothing";
  if (node_.IsMap()) return "a mapping";
  if (node_.IsSequence()) return "a sequence of " + std::to_string(node_.size()) + " items";
  return "'" + node_.Scalar() + "'";
}

void YamlNode::fail_word(const std::string& text, const std::vector<std::string>& words) const {
  const std::string near = nearest_word(text, words);
  fail("expected one of " + join(words, " | ") + ", got '" + text + "'" +
       (near.empty() ? "" : " (did you mean '" + near + "'?)"));
}

void YamlNode::expect_map() const {
  if (!node_.IsMap()) fail("expected a mapping of keys, got " + describe());
}

void YamlNode::check_keys(const std::vector<std::string>& known) const {
  expect_map();
  std::map<std::string, int> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const YAML::Node key_node = it->first, value = it->second;  // copies: the iterator's proxy is a temporary
    const std::string sub = key_.empty() ? "" : key_ + ".";
    if (!key_node.IsScalar()) make_child(&key_node, value, key_).fail("expected plain key names, got a complex key");
    const std::string name = key_node.Scalar();
    const YamlNode child_node = make_child(&key_node, value, sub + name);
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      const std::string near = nearest_word(name, known);
      child_node.fail("unknown key '" + name + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
                      "; expected one of: " + join(known));
    }
    const auto [previous, inserted] = seen.emplace(name, child_node.line());
    if (!inserted)
      child_node.fail("key '" + name + "' given twice (lines " + std::to_string(previous->second) + " and " +
                      std::to_string(child_node.line()) + ")");
  }
}

std::optional<YamlNode> YamlNode::find(const std::string& name) const {
  if (!node_.IsMap()) return std::nullopt;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const YAML::Node key_node = it->first, value = it->second;
    if (key_node.IsScalar() && key_node.Scalar() == name)
      return make_child(&key_node, value, key_.empty() ? name : key_ + "." + name);
  }
  return std::nullopt;
}

YamlNode YamlNode::child(const std::string& name) const {
  expect_map();
  auto found = find(name);
  if (!found) fail("missing key '" + name + "'");
  return *found;
}

std::optional<ScaledNode> YamlNode::find_unit(const UnitKeys& spellings) const {
  std::optional<ScaledNode> out;
  for (const auto& [name, factor] : spellings) {
    auto found = find(name);
    if (!found) continue;
    if (out)
      found->fail("expected one of " + join(names_of(spellings), " or ") + ", got both '" +
                  out->node.key().substr(out->node.key().rfind('.') + 1) + "' (line " +
                  std::to_string(out->node.line()) + ") and '" + name + "'");
    out = ScaledNode{*found, factor};
  }
  return out;
}

ScaledNode YamlNode::child_unit(const UnitKeys& spellings) const {
  expect_map();
  auto found = find_unit(spellings);
  if (!found) fail("missing key: expected one of " + join(names_of(spellings), " or "));
  return *found;
}

std::vector<YamlNode> YamlNode::items() const {
  if (!node_.IsSequence()) fail("expected a sequence, got " + describe());
  std::vector<YamlNode> out;
  int index = 0;
  for (const auto& item : node_) {
    ++index;
    out.push_back(make_child(nullptr, item, key_ + "[" + std::to_string(index) + "]"));
  }
  return out;
}

std::vector<YamlNode> YamlNode::named_items() const {
  std::vector<YamlNode> out = items();
  for (auto& item : out) {
    if (!item.is_map()) continue;
    if (const auto name = item.find("name"); name && name->is_scalar() && !name->yaml().Scalar().empty())
      item.key_ = key_ + "." + name->yaml().Scalar();
  }
  return out;
}

std::string YamlNode::as_string() const {
  if (!node_.IsScalar()) fail("expected a string, got " + describe());
  return node_.Scalar();
}

double YamlNode::as_number() const {
  if (!node_.IsScalar()) fail("expected a number, got " + describe());
  const std::string& text = node_.Scalar();
  const auto value = parse_expression(text);
  if (!value) {
    std::string lower = text;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
      fail("expected a finite number, got '" + text + "'");
    fail("expected a number (or an expression such as -pi/3), got '" + text + "'");
  }
  if (!std::isfinite(*value)) fail("expected a finite number, got '" + text + "'");
  return *value;
}

bool YamlNode::as_bool() const {
  if (node_.IsScalar()) {
    bool value = false;
    if (YAML::convert<bool>::decode(node_, value)) return value;
  }
  fail("expected true or false, got " + describe());
}

long long YamlNode::as_integer(long long min, long long max) const {
  const double value = as_number();
  if (value != std::floor(value)) fail("expected an integer, got '" + node_.Scalar() + "'");
  if (value < static_cast<double>(min) || value > static_cast<double>(max))
    fail("expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got '" + node_.Scalar() +
         "'");
  return static_cast<long long>(value);
}

Eigen::VectorXd YamlNode::as_vector(int size, double scale) const {
  if (!node_.IsSequence())
    fail("expected a sequence of " + (size >= 0 ? std::to_string(size) + " numbers" : std::string("numbers")) +
         ", got " + describe());
  const auto values = items();
  if (size >= 0 && static_cast<int>(values.size()) != size)
    fail("expected " + std::to_string(size) + " values, got " + std::to_string(values.size()));
  if (values.empty()) fail("expected at least one value, got none");
  Eigen::VectorXd out(static_cast<Eigen::Index>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) out[static_cast<Eigen::Index>(i)] = values[i].as_number() * scale;
  return out;
}

}  // namespace holotrack::io
