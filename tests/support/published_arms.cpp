#include "support/published_arms.hpp"

#include <numbers>

namespace holotrack::test {

namespace {

using std::numbers::pi;

double deg(double degrees) { return degrees * pi / 180.0; }

}  // namespace

PublishedArm panda() {
  return {"Panda",
          "panda/panda_arm.urdf",
          "panda_link0",
          "panda_link8",
          {"panda_link1", "panda_link2", "panda_link3", "panda_link4", "panda_link5", "panda_link6", "panda_link7"},
          Convention::Modified,
          {{0, 0.333, 0},
           {0, 0, -pi / 2},
           {0, 0.316, pi / 2},
           {0.0825, 0, pi / 2},
           {-0.0825, 0.384, -pi / 2},
           {0, 0, pi / 2},
           {0.088, 0, pi / 2}},
          0.107,
          {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973},
          {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973},
          {2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100}};
}

PublishedArm iiwa14() {
  const std::vector<double> range_deg{170, 120, 170, 120, 170, 120, 175};
  const std::vector<double> speed_deg{85, 85, 100, 75, 130, 135, 135};
  PublishedArm arm{
      "Iiwa14",
      "iiwa14/iiwa14.urdf",
      "iiwa_link_0",
      "iiwa_link_ee",
      {"iiwa_link_1", "iiwa_link_2", "iiwa_link_3", "iiwa_link_4", "iiwa_link_5", "iiwa_link_6", "iiwa_link_7"},
      Convention::Standard,
      {{0, 0.36, -pi / 2},
       {0, 0, pi / 2},
       {0, 0.42, pi / 2},
       {0, 0, -pi / 2},
       {0, 0.40, -pi / 2},
       {0, 0, pi / 2},
       {0, 0.126, 0}},
      0.0,
      {},
      {},
      {}};
  for (std::size_t i = 0; i < range_deg.size(); ++i) {
    arm.lower_rad.push_back(-deg(range_deg[i]));
    arm.upper_rad.push_back(deg(range_deg[i]));
    arm.velocity_radps.push_back(deg(speed_deg[i]));
  }
  return arm;
}

PublishedArm ur5e() {
  return {
      "Ur5e",
      "ur5e/ur5e.urdf",
      "base_link",
      "tool0",
      {"shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link", "wrist_3_link"},
      Convention::Standard,
      {{0, 0.1625, pi / 2}, {-0.425, 0, 0}, {-0.3922, 0, 0}, {0, 0.1333, pi / 2}, {0, 0.0997, -pi / 2}, {0, 0.0996, 0}},
      0.0,
      std::vector<double>(6, -deg(360)),
      std::vector<double>(6, deg(360)),
      std::vector<double>(6, deg(180))};
}

}  // namespace holotrack::test
