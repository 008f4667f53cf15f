#pragma once
// URDF text for test chains, and (when KDL is found) KDL chains and conversions for oracle tests.
// The URDF writers let the SAME text be loaded by holotrack::model::parse_urdf and by kdl_parser.
#include <Eigen/Geometry>
#include <random>
#include <string>

#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/model/robot.hpp"

#ifdef HOLOTRACK_HAVE_KDL
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#endif

namespace holotrack::test {

// URDF text of a serial Robot (e.g. test::random_chain): one link per moving frame F_0..F_n, moving joints
// with origin = parent_T_joint, and a fixed joint for every link placed off its frame (e.g. the tool).
// Rotations are written as URDF rpy with 17 significant digits. Base and tip keep the robot's link names.
std::string urdf_from_robot(const model::Robot& robot);

// Random URDF text of a serial chain "base" -> "tip" with n_moving moving joints (revolute, continuous,
// prismatic), fixed joints interleaved (also before the first and after the last moving joint), axes
// +-x/+-y/+-z or arbitrary (not normalised, as URDF allows), random origins up to 0.3 m, random rpy.
std::string random_chain_urdf(std::mt19937& rng, int n_moving);

// A configuration inside the limits, with infinite (continuous) limits replaced by [-pi, pi].
Eigen::VectorXd random_configuration_finite(std::mt19937& rng, const model::Robot& robot);

#ifdef HOLOTRACK_HAVE_KDL
// kdl_parser::treeFromString / treeFromFile, then Tree::getChain(base, tip); throws std::runtime_error.
KDL::Chain kdl_chain_from_string(const std::string& xml, const std::string& base, const std::string& tip);
KDL::Chain kdl_chain_from_file(const std::string& path, const std::string& base, const std::string& tip);
Eigen::Isometry3d to_eigen(const KDL::Frame& f);
kinematics::Matrix6X to_eigen(const KDL::Jacobian& j);  // rows [v; omega], as ours
#endif

}  // namespace holotrack::test
