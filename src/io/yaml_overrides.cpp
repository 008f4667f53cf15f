#include <algorithm>
#include <array>
#include <cctype>
#include <optional>

#include "holotrack/io/yaml_reader.hpp"

namespace holotrack::io {
namespace {

// Spellings of one quantity in different units: setting one removes the others.
constexpr std::array<std::array<const char*, 2>, 3> kUnitSiblings{
    {{"_radps", "_degps"}, {"_rad", "_deg"}, {"_m", "_mm"}}};

std::vector<std::string> unit_siblings(const std::string& key) {
  auto ends_with = [&](const std::string& suffix) {
    return key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  for (const auto& pair : kUnitSiblings)
    for (int k = 0; k < 2; ++k)
      if (ends_with(pair[static_cast<std::size_t>(k)])) {
        const std::string base = key.substr(0, key.size() - std::string(pair[static_cast<std::size_t>(k)]).size());
        return {base + pair[static_cast<std::size_t>(1 - k)]};
      }
  return {};
}

std::vector<std::string> split(const std::string& key) {
  std::vector<std::string> out(1);
  for (char c : key) {
    if (c == '.')
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

std::optional<std::size_t> as_index(const std::string& segment) {
  if (segment.empty() || !std::all_of(segment.begin(), segment.end(), [](unsigned char c) { return std::isdigit(c); }))
    return std::nullopt;
  if (segment.size() > 9) return std::size_t{1000000000};  // out of range for any sequence here
  return static_cast<std::size_t>(std::stoul(segment));
}

std::string scalar_of(const YAML::Node& map, const char* key) {
  if (!map.IsMap()) return {};
  const YAML::Node value = map[key];
  return value && value.IsScalar() ? value.Scalar() : std::string();
}

// One --set key=value being applied: its key, its text for messages, and the document's source.
struct Override {
  const std::string& source;
  const std::string& key;
  std::string text;  // key=value

  [[noreturn]] void fail(const std::string& message) const {
    throw Error({source, 0, key}, "override '" + text + "': " + message);
  }
};

YAML::Node parse_value(const Override& override, const std::string& value) {
  try {
    return YAML::Load(value);
  } catch (const YAML::Exception& e) {
    override.fail("the value is not valid YAML (" + e.msg + ")");
  }
}

// The item of a sequence a key segment names: by index from 0, or by the item's `name` (else `type`).
YAML::Node sequence_item(const Override& override, const YAML::Node& sequence, const std::string& segment,
                         const std::string& path) {
  if (const auto index = as_index(segment)) {
    if (*index >= sequence.size())
      override.fail("index " + segment + " is out of range: '" + path + "' has " + std::to_string(sequence.size()) +
                    " items, counted from 0");
    YAML::Node item;
    item.reset(sequence[*index]);
    return item;
  }
  std::vector<std::string> names;
  std::optional<YAML::Node> found;
  for (std::size_t k = 0; k < sequence.size(); ++k) {
    const YAML::Node item = sequence[k];
    std::string name = scalar_of(item, "name");
    if (name.empty()) name = scalar_of(item, "type");
    if (!found && name == segment) {
      found.emplace();
      found->reset(item);
    }
    names.push_back(name.empty() ? std::to_string(k) : name);
  }
  if (found) return *found;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  override.fail("no item named '" + segment + "' in '" + path + "' (items: " + list + ")");
}

// The value of a mapping's key (a handle into the document), or nothing when the mapping lacks the key.
std::optional<YAML::Node> map_value(const YAML::Node& map, const std::string& segment) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node k = it->first;
    if (k.IsScalar() && k.Scalar() == segment) {
      YAML::Node value;
      value.reset(it->second);
      return value;
    }
  }
  return std::nullopt;
}

// Walks the dotted key from the root, creating missing mapping keys, and binds the last one to the parsed value;
// setting a key in one unit removes its sibling in the other (speed_radps vs speed_degps).
void apply_override(YamlDocument& doc, const std::string& key, const std::string& value) {
  const Override override{doc.source, key, key + "=" + value};
  const std::vector<std::string> segments = split(key);
  for (const auto& s : segments)
    if (s.empty()) override.fail("expected a dotted key such as task.period_s, got an empty segment");
  const YAML::Node parsed = parse_value(override, value);
  if (doc.root.IsNull()) doc.root = YAML::Node(YAML::NodeType::Map);
  if (!doc.root.IsMap()) override.fail("the document is not a mapping");

  YAML::Node current = doc.root;
  std::string path;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string& segment = segments[i];
    const bool last = i + 1 == segments.size();
    const std::string here = path.empty() ? segment : path + "." + segment;
    YAML::Node next;
    if (current.IsSequence()) {
      next.reset(sequence_item(override, current, segment, path));
    } else if (current.IsMap()) {
      if (const auto existing = map_value(current, segment)) {
        next.reset(*existing);
      } else {
        if (last)
          for (const auto& sibling : unit_siblings(segment)) current.remove(sibling);
        next.reset(last ? parsed : YAML::Node(YAML::NodeType::Map));
        current[segment] = next;
        doc.overridden.emplace_back(next, override.text);
        current.reset(next);  // moves the cursor (operator= would assign through it)
        path = here;
        continue;
      }
    } else {
      override.fail("'" + path + "' is a single value, not a mapping or a sequence, so it has no '" + segment + "'");
    }
    if (last) {
      if (current.IsMap())
        for (const auto& sibling : unit_siblings(segment)) current.remove(sibling);
      next = parsed;  // rebinds the node in the document to the parsed value
      doc.overridden.emplace_back(next, override.text);
    }
    current.reset(next);
    path = here;
  }
}

}  // namespace

void apply_overrides(YamlDocument& doc, const std::vector<std::pair<std::string, std::string>>& overrides) {
  for (const auto& [key, value] : overrides) apply_override(doc, key, value);
}

}  // namespace holotrack::io
