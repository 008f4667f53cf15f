# Tests of the ROS 1 nodes (added from ros/CMakeLists.txt when they are built). File names end in
# _rostest.cpp so that tests/CMakeLists.txt's *_test.cpp glob leaves them to this file.
#  holotrack_ros_core_tests     the ROS-free pieces: joints by name, the control period, its log, setup (C++20)
#  holotrack_ros_message_tests  baxter_core_msgs/JointCommand: checksum, name, definition, wire format (C++17)
#  holotrack_ros_loop_tests     a master on loopback, both nodes, a thesis scenario over the topics (C++17)
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(holotrack_ros_core_tests
  named_joints_rostest.cpp control_period_rostest.cpp control_log_rostest.cpp node_setup_rostest.cpp)
target_link_libraries(holotrack_ros_core_tests PRIVATE holotrack_ros_core holotrack_test_support holotrack_warnings
  GTest::gtest_main)
gtest_discover_tests(holotrack_ros_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

add_executable(holotrack_ros_message_tests joint_command_rostest.cpp)
target_link_libraries(holotrack_ros_message_tests PRIVATE holotrack_ros_msgs holotrack_warnings GTest::gtest_main)
set_target_properties(holotrack_ros_message_tests PROPERTIES CXX_STANDARD 17)
target_compile_definitions(holotrack_ros_message_tests PRIVATE
  HOLOTRACK_ROS_MSG_FILE="${HOLOTRACK_ROS_MSG}"
  HOLOTRACK_ROS_JOINT_COMMAND_MD5="${HOLOTRACK_ROS_JOINT_COMMAND_MD5}")
gtest_discover_tests(holotrack_ros_message_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

add_executable(holotrack_ros_loop_tests loop_rostest.cpp ros_processes.cpp)
target_link_libraries(holotrack_ros_loop_tests PRIVATE holotrack_ros_core holotrack_warnings GTest::gtest)
set_target_properties(holotrack_ros_loop_tests PROPERTIES CXX_STANDARD 17)
target_compile_definitions(holotrack_ros_loop_tests PRIVATE
  HOLOTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HOLOTRACK_ROS_NODE_PATH="$<TARGET_FILE:holotrack_ros>"
  HOLOTRACK_ROS_PLANT_PATH="$<TARGET_FILE:holotrack_ros_plant>")
add_dependencies(holotrack_ros_loop_tests holotrack_ros holotrack_ros_plant)
# One process holds the master and the test's own node: the tests run in it, in order, not one per ctest entry.
add_test(NAME holotrack_ros_loop COMMAND holotrack_ros_loop_tests)
set_tests_properties(holotrack_ros_loop PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
