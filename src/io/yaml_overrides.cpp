#include <algorithm>
#include <array>
#include <cctype>
#include <optional>

#include "holotrack/io/yaml_reader.hpp"

namespace holotrack::io {
namespace {

// Spellings of one quantity in different units: setting one removes the others.
constexpr std::array<std::array<const char*, 2>, 3> kUnitSiblings{{{"_radps", "_degps"}, {"_rad", "_deg"}, {"_m", "_mm"}}};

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

}  // namespace

void apply_overrides(YamlDocument& doc, const std::vector<std::pair<std::string, std::string>>& overrides) {
  for (const auto& entry : overrides) {
    const std::string& key = entry.first;  // not a structured binding: clang 14 cannot capture one in a lambda
    const std::string& value = entry.second;
    const std::string text = key + "=" + value;
    auto fail = [&](const std::string& message) {
      throw Error({doc.source, 0, key}, "override '" + text + "': " + message);
    };
    const std::vector<std::string> segments = split(key);
    for (const auto& s : segments)
      if (s.empty()) fail("expected a dotted key such as task.period_s, got an empty segment");
    YAML::Node parsed;
    try {
      parsed = YAML::Load(value);
    } catch (const YAML::Exception& e) {
      fail("the value is not valid YAML (" + e.msg + ")");
    }
    if (doc.root.IsNull()) doc.root = YAML::Node(YAML::NodeType::Map);
    if (!doc.root.IsMap()) fail("the document is not a mapping");

    YAML::Node current = doc.root;
    std::string path;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const std::string& segment = segments[i];
      const bool last = i + 1 == segments.size();
      const std::string here = path.empty() ? segment : path + "." + segment;
      YAML::Node next;
      bool found = false;
      if (current.IsSequence()) {
        if (const auto index = as_index(segment)) {
          if (*index >= current.size())
            fail("index " + segment + " is out of range: '" + path + "' has " + std::to_string(current.size()) +
                 " items, counted from 0");
          next.reset(current[*index]);
          found = true;
        } else {
          std::vector<std::string> names;
          for (std::size_t k = 0; k < current.size(); ++k) {
            const YAML::Node item = current[k];
            std::string name = scalar_of(item, "name");
            if (name.empty()) name = scalar_of(item, "type");
            if (!found && name == segment) next.reset(item), found = true;
            names.push_back(name.empty() ? std::to_string(k) : name);
          }
          if (!found) {
            std::string list;
            for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
            fail("no item named '" + segment + "' in '" + path + "' (items: " + list + ")");
          }
        }
      } else if (current.IsMap()) {
        for (auto it = current.begin(); it != current.end(); ++it) {
          const YAML::Node k = it->first;
          if (k.IsScalar() && k.Scalar() == segment) {
            next.reset(it->second);
            found = true;
            break;
          }
        }
        if (!found) {
          if (last)
            for (const auto& sibling : unit_siblings(segment)) current.remove(sibling);
          next.reset(last ? parsed : YAML::Node(YAML::NodeType::Map));
          current[segment] = next;
          doc.overridden.emplace_back(next, text);
          current.reset(next);  // moves the cursor (operator= would assign through it)
          path = here;
          continue;
        }
      } else {
        fail("'" + path + "' is a single value, not a mapping or a sequence, so it has no '" + segment + "'");
      }
      if (last) {
        if (current.IsMap())
          for (const auto& sibling : unit_siblings(segment)) current.remove(sibling);
        next = parsed;  // rebinds the node in the document to the parsed value
        doc.overridden.emplace_back(next, text);
      }
      current.reset(next);
      path = here;
    }
  }
}

}  // namespace holotrack::io
