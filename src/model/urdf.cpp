#include "holotrack/model/urdf.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "holotrack/error.hpp"
#include "holotrack/number_text.hpp"

namespace holotrack::model {
namespace {

// Where each <link> and <joint> element starts (1-based lines, from TinyXML). Links and joints may share
// names (Baxter's joint "right_hand" leads to the link "right_hand"), so they are kept apart.
struct ElementLines {
  std::map<std::string, int> links;
  std::map<std::string, int> joints;
};

// Throws for malformed XML with TinyXML's line and description; urdfdom would only log and return null.
ElementLines index_elements(const std::string& xml, const std::string& source) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    throw Error({source, doc.ErrorRow() > 0 ? doc.ErrorRow() : 0, "xml"},
                std::string("malformed XML: ") + doc.ErrorDesc() + " (column " + std::to_string(doc.ErrorCol()) + ")");
  }
  ElementLines lines;
  const TiXmlElement* robot = doc.RootElement();
  if (!robot) return lines;
  // child link -> (parent link, joint name, line): a loop or a link with two parents is refused here, before
  // urdfdom links the tree with shared pointers (it would build a reference cycle and leak it).
  struct Edge {
    std::string parent, joint;
    int line;
  };
  std::map<std::string, Edge> parent_of;
  auto link_of = [](const TiXmlElement* joint, const char* tag) -> const char* {
    const TiXmlElement* e = joint->FirstChildElement(tag);
    return e ? e->Attribute("link") : nullptr;
  };
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    if (e->ValueStr() == "link") lines.links.emplace(name, e->Row());
    if (e->ValueStr() != "joint") continue;
    lines.joints.emplace(name, e->Row());
    const char* parent = link_of(e, "parent");
    const char* child = link_of(e, "child");
    if (!parent || !child) continue;  // urdfdom reports the missing element
    const std::string key = std::string("joint ") + name;
    if (std::string(parent) == child)
      throw Error({source, e->Row(), key},
                  std::string("expected a child link other than the parent, got '") + child + "' for both (a loop)");
    const auto [it, inserted] = parent_of.emplace(child, Edge{parent, name, e->Row()});
    if (!inserted)
      throw Error({source, e->Row(), key}, std::string("link '") + child + "' is already the child of joint '" +
                                               it->second.joint + "' (line " + std::to_string(it->second.line) +
                                               "); expected a tree, where every link has at most one parent");
  }
  // With one parent per link, a loop is a walk up the parents that comes back.
  for (const auto& [start, edge] : parent_of) {
    std::string link = edge.parent;
    for (std::size_t steps = 0; steps <= parent_of.size(); ++steps) {
      if (link == start)
        throw Error({source, edge.line, "joint " + edge.joint},
                    "the joints form a loop through link '" + start + "'; expected a tree");
      const auto up = parent_of.find(link);
      if (up == parent_of.end()) break;
      link = up->second.parent;
    }
  }
  return lines;
}

// urdfdom reports why it rejects a document only through console_bridge; collect those messages for the
// duration of one parse. console_bridge's handler is process-wide, hence the lock (loading is not real-time).
class CapturedLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml, std::vector<std::string>& messages) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  CapturedLog capture;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (...) {
    console_bridge::useOutputHandler(previous);
    throw;
  }
  console_bridge::useOutputHandler(previous);
  messages = std::move(capture.messages);
  return model;
}

const char* joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  t.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z).toRotationMatrix();
  return t;
}

bool is_finite(const Eigen::Isometry3d& t) { return t.matrix().allFinite(); }

struct ChainWalker {
  const std::string& source;
  const ElementLines& lines;
  const urdf::ModelInterface& model;

  static int find(const std::map<std::string, int>& m, const std::string& name) {
    const auto it = m.find(name);
    return it == m.end() ? 0 : it->second;
  }
  ErrorLocation at_link(const std::string& name) const {
    return {source, find(lines.links, name), "link '" + name + "'"};
  }
  ErrorLocation at_joint(const std::string& name) const {
    return {source, find(lines.joints, name), "joint '" + name + "'"};
  }

  std::string find_tip(const std::string& base) const {
    auto link = model.getLink(base);
    while (!link->child_links.empty()) {
      if (link->child_links.size() > 1) {
        std::string names;
        for (const auto& c : link->child_links) names += (names.empty() ? "" : ", ") + c->name;
        throw Error(at_link(link->name),
                    "the tree branches here (children: " + names + "); name the chain's tip link explicitly");
      }
      link = link->child_links.front();
    }
    return link->name;
  }

  // Joints from base to tip, in chain order; nullopt when tip is not below base.
  std::optional<std::vector<urdf::JointConstSharedPtr>> joints_between(const std::string& base,
                                                                       const std::string& tip) const {
    std::vector<urdf::JointConstSharedPtr> path;
    auto link = model.getLink(tip);
    while (link && link->name != base) {
      if (!link->parent_joint) return std::nullopt;
      path.push_back(link->parent_joint);
      link = model.getLink(link->parent_joint->parent_link_name);
    }
    std::reverse(path.begin(), path.end());
    return path;
  }
};

// The first "[name]" in urdfdom's messages that names a joint or link of the document.
ErrorLocation locate_rejection(const std::vector<std::string>& messages, const ElementLines& lines,
                               const std::string& source) {
  for (const auto& m : messages) {
    for (std::size_t open = m.find('['); open != std::string::npos; open = m.find('[', open + 1)) {
      const std::size_t close = m.find(']', open + 1);
      if (close == std::string::npos) break;
      const std::string name = m.substr(open + 1, close - open - 1);
      const bool joint_context = m.find("oint") != std::string::npos;
      const auto j = lines.joints.find(name);
      const auto l = lines.links.find(name);
      if (j != lines.joints.end() && (joint_context || l == lines.links.end()))
        return {source, j->second, "joint '" + name + "'"};
      if (l != lines.links.end()) return {source, l->second, "link '" + name + "'"};
    }
  }
  return {source, 0, ""};
}

}  // namespace

UrdfChain parse_urdf_chain(const std::string& xml, const ChainSelection& chain, const std::string& source_name) {
  const ElementLines lines = index_elements(xml, source_name);
  std::vector<std::string> messages;
  urdf::ModelInterfaceSharedPtr model = parse_with_urdfdom(xml, messages);
  if (!model) {
    std::string why;
    for (const auto& m : messages) why += (why.empty() ? "" : "; ") + m;
    if (why.empty()) why = "no reason given";
    throw Error(locate_rejection(messages, lines, source_name), "not a valid URDF document (urdfdom: " + why + ")");
  }
  ChainWalker walker{source_name, lines, *model};

  const std::string base = chain.base_link.empty() ? model->getRoot()->name : chain.base_link;
  using Rule = ChainProblem::Rule;
  auto refused = [](Rule rule, std::string message, ErrorLocation where) {
    return UrdfChain{std::nullopt, ChainProblem{rule, std::move(message), std::move(where)}};
  };
  if (!model->getLink(base))
    return refused(Rule::NoBaseLink, "no link named '" + base + "' in the URDF", {source_name, 0, "base_link"});
  const std::string tip = chain.tip_link.empty() ? walker.find_tip(base) : chain.tip_link;
  if (!model->getLink(tip))
    return refused(Rule::NoTipLink, "no link named '" + tip + "' in the URDF", {source_name, 0, "tip_link"});
  const auto chain_joints = walker.joints_between(base, tip);
  if (!chain_joints)
    return refused(Rule::TipNotBelowBase, "tip link '" + tip + "' is not below base link '" + base + "'",
                   walker.at_link(tip));

  std::vector<Joint> joints;
  std::vector<LinkPlacement> links{{base, 0, Eigen::Isometry3d::Identity()}};
  std::vector<double> lower, upper, velocity;
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();  // fixed transforms since the last moving frame

  for (const auto& uj : *chain_joints) {
    const Eigen::Isometry3d origin = to_isometry(uj->parent_to_joint_origin_transform);
    if (!is_finite(origin)) throw Error(walker.at_joint(uj->name), "origin has a NaN or infinite value");
    pending = pending * origin;
    if (uj->type == urdf::Joint::FIXED) {
      links.push_back({uj->child_link_name, static_cast<int>(joints.size()), pending});
      continue;
    }
    Joint j;
    j.name = uj->name;
    switch (uj->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: j.type = JointType::Revolute; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::Prismatic; break;
      default:
        throw Error(walker.at_joint(uj->name),
                    std::string("joint type '") + joint_type_name(uj->type) +
                        "' not supported (expected revolute, continuous, prismatic or fixed)");
    }
    j.parent_T_joint = pending;
    j.axis_in_joint = Eigen::Vector3d(uj->axis.x, uj->axis.y, uj->axis.z);
    if (!j.axis_in_joint.allFinite() || j.axis_in_joint.norm() < 1e-12)
      throw Error(walker.at_joint(uj->name), "expected a finite non-zero axis, got (" + format_number(uj->axis.x, 12) +
                                                 " " + format_number(uj->axis.y, 12) + " " +
                                                 format_number(uj->axis.z, 12) + ")");
    const double inf = std::numeric_limits<double>::infinity();
    const bool bounded = uj->type != urdf::Joint::CONTINUOUS && uj->limits;
    if (bounded && !(uj->limits->lower <= uj->limits->upper))
      throw Error(walker.at_joint(uj->name), "expected limit lower <= upper, got lower " +
                                                 format_number(uj->limits->lower, 12) + " > upper " +
                                                 format_number(uj->limits->upper, 12));
    lower.push_back(bounded ? uj->limits->lower : -inf);
    upper.push_back(bounded ? uj->limits->upper : inf);
    velocity.push_back(uj->limits && uj->limits->velocity > 0 ? uj->limits->velocity : inf);
    joints.push_back(std::move(j));
    pending = Eigen::Isometry3d::Identity();
    links.push_back({uj->child_link_name, static_cast<int>(joints.size()), pending});
  }
  if (joints.empty()) {
    ErrorLocation where = walker.at_link(base);
    where.key = "chain";
    throw Error(where, "no moving joint between '" + base + "' and '" + tip + "' (only fixed joints)");
  }

  JointLimits limits;
  limits.position_lower = Eigen::Map<Eigen::VectorXd>(lower.data(), static_cast<Eigen::Index>(lower.size()));
  limits.position_upper = Eigen::Map<Eigen::VectorXd>(upper.data(), static_cast<Eigen::Index>(upper.size()));
  limits.velocity_max = Eigen::Map<Eigen::VectorXd>(velocity.data(), static_cast<Eigen::Index>(velocity.size()));
  return UrdfChain{Robot(model->getName(), std::move(joints), std::move(links), std::move(limits), source_name), {}};
}

UrdfChain load_urdf_chain(const std::string& path, const ChainSelection& chain) {
  std::ifstream in(path);
  if (!in) throw Error({path, 0, ""}, "cannot open the URDF file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_urdf_chain(text.str(), chain, path);
}

namespace {

Robot robot_of(UrdfChain loaded) {
  if (loaded.problem) throw Error(loaded.problem->where, loaded.problem->message);
  return std::move(*loaded.robot);
}

}  // namespace

Robot parse_urdf(const std::string& xml, const ChainSelection& chain, const std::string& source_name) {
  return robot_of(parse_urdf_chain(xml, chain, source_name));
}

Robot load_urdf(const std::string& path, const ChainSelection& chain) { return robot_of(load_urdf_chain(path, chain)); }

}  // namespace holotrack::model
