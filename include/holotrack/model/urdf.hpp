#pragma once
// Serial chains from URDF (urdfdom): base link -> tip link, fixed joints folded in.
#include <optional>
#include <string>

#include "holotrack/error.hpp"
#include "holotrack/model/robot.hpp"

namespace holotrack::model {

struct ChainSelection {
  std::string base_link;  // empty: the URDF's root link
  std::string tip_link;   // empty: the single leaf below base (error when the tree branches)
};

// A chain selection the URDF cannot give (the selection's mistake, not the URDF's): which rule, the message and
// where the URDF places it (line 0 and key "base_link" / "tip_link" for an absent link; the tip link's line and key
// "link '<tip>'" for a tip not below the base).
struct ChainProblem {
  enum class Rule { NoBaseLink, NoTipLink, TipNotBelowBase };
  Rule rule = Rule::NoBaseLink;
  std::string message;
  ErrorLocation where;
};
// The robot, or the selection's problem; every other URDF error throws holotrack::Error as load_urdf does.
struct UrdfChain {
  std::optional<Robot> robot;
  std::optional<ChainProblem> problem;
};
UrdfChain load_urdf_chain(const std::string& path, const ChainSelection& chain);
UrdfChain parse_urdf_chain(const std::string& xml, const ChainSelection& chain, const std::string& source_name);

// Throws holotrack::Error naming the file, line (where it can be found) and the problem (a ChainProblem too).
Robot load_urdf(const std::string& path, const ChainSelection& chain);
Robot parse_urdf(const std::string& xml, const ChainSelection& chain, const std::string& source_name);

}  // namespace holotrack::model
