#pragma once
// Serial chains from URDF (urdfdom): base link -> tip link, fixed joints folded in.
#include <optional>
#include <string>

#include "holotrack/model/robot.hpp"

namespace holotrack::model {

struct ChainSelection {
  std::string base_link;  // empty: the URDF's root link
  std::string tip_link;   // empty: the single leaf below base (error when the tree branches)
};

// Throws holotrack::Error naming the file, line (where it can be found) and the problem.
Robot load_urdf(const std::string& path, const ChainSelection& chain);
Robot parse_urdf(const std::string& xml, const ChainSelection& chain, const std::string& source_name);

}  // namespace holotrack::model
