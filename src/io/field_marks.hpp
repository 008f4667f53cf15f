#pragma once
// The YAML node each value of the tracking problem was read from, by its field path (task/problem_rules.hpp):
// a rule of the task layer reports the path where it failed, and the scenario reader fails at that node.
// Private to src/io.
#include <string>
#include <vector>

#include "holotrack/io/yaml_reader.hpp"
#include "holotrack/task/problem_rules.hpp"

namespace holotrack::io::detail {

class FieldMarks {
 public:
  // `node` is where the value at `path` was read; `note` is appended to an error there (e.g. how to give it).
  void mark(task::FieldPath path, const YamlNode& node, std::string note = "") {
    marks_.push_back({std::move(path), node, std::move(note)});
  }
  // Fails at the node marked for the problem's path or, failing that, for its nearest marked ancestor (an item's
  // list first: velocity_max[2], then velocity_max); at `fallback` when none is marked. The last mark of a path wins.
  [[noreturn]] void fail(const task::RuleProblem& problem, const YamlNode& fallback) const {
    for (task::FieldPath path = problem.path;;) {
      for (auto m = marks_.rbegin(); m != marks_.rend(); ++m)
        if (m->path == path) m->node.fail(problem.message + m->note);
      if (path.empty()) break;
      if (path.back().index >= 0)
        path.back().index = -1;
      else
        path.pop_back();
    }
    fallback.fail(problem.message);
  }

 private:
  struct Mark {
    task::FieldPath path;
    YamlNode node;
    std::string note;
  };
  std::vector<Mark> marks_;
};

// `path` below `prefix`: the constraint's {D, 0} under {constraints, 2} is constraints[2].D[0].
inline task::FieldPath under(task::FieldPath prefix, const task::FieldPath& path) {
  prefix.insert(prefix.end(), path.begin(), path.end());
  return prefix;
}

}  // namespace holotrack::io::detail
