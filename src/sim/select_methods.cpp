#include <algorithm>

#include "holotrack/error.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::sim {

std::vector<std::size_t> select_methods(const io::Scenario& scenario, const std::vector<std::string>& names,
                                        const std::string& key) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < scenario.methods.size(); ++i) {
    const auto& m = scenario.methods[i];
    const bool chosen = names.empty() || std::any_of(names.begin(), names.end(), [&](const std::string& name) {
                          return name == m.label || name == control::to_string(m.kind);
                        });
    if (chosen) out.push_back(i);
  }
  for (const auto& name : names) {
    const bool matched = std::any_of(scenario.methods.begin(), scenario.methods.end(), [&](const auto& m) {
      return name == m.label || name == control::to_string(m.kind);
    });
    if (!matched) {
      std::string labels;
      for (const auto& m : scenario.methods)
        labels += (labels.empty() ? "" : ", ") + m.label + " (" + control::to_string(m.kind) + ")";
      throw Error({"", 0, key}, "expected a method type (kc, qp, sqp) or a method name of " + scenario.source + " (" +
                                    (labels.empty() ? "it has none" : labels) + "), got '" + name + "'");
    }
  }
  return out;
}

}  // namespace holotrack::sim
