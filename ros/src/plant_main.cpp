// holotrack_ros_plant: see holotrack_ros/plant_node.hpp and docs/ros.md.
#include <iostream>

#include "holotrack/error.hpp"
#include "holotrack_ros/plant_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "holotrack_ros_plant");
  try {
    ros::NodeHandle nh;
    ros::NodeHandle private_nh("~");
    holotrack::ros_nodes::PlantNode node(nh, private_nh);
    return node.run();
  } catch (const holotrack::Error& e) {
    std::cerr << "holotrack_ros_plant: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "holotrack_ros_plant: " << e.what() << '\n';
    return 1;
  }
}
