// holotrack_ros: see holotrack_ros/controller_node.hpp and docs/ros.md.
#include <iostream>

#include "holotrack/error.hpp"
#include "holotrack_ros/controller_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "holotrack_ros");
  try {
    ros::NodeHandle nh;
    ros::NodeHandle private_nh("~");
    holotrack::ros_nodes::ControllerNode node(nh, private_nh);
    return node.run();
  } catch (const holotrack::Error& e) {
    std::cerr << "holotrack_ros: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "holotrack_ros: " << e.what() << '\n';
    return 1;
  }
}
