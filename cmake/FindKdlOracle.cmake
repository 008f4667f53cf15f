# KDL (orocos-kdl) and kdl_parser as an independent oracle for tests and a peer for benchmarks.
# kdl_parser's own CMake config drags in ROS 2's ament tooling, so the library is found directly.
# Defines the imported target holotrack::kdl_oracle when both are present.
find_package(orocos_kdl QUIET)
find_library(HOLOTRACK_KDL_PARSER_LIBRARY kdl_parser)
find_path(HOLOTRACK_KDL_PARSER_INCLUDE kdl_parser/kdl_parser.hpp)
if(orocos_kdl_FOUND AND HOLOTRACK_KDL_PARSER_LIBRARY AND HOLOTRACK_KDL_PARSER_INCLUDE
   AND NOT TARGET holotrack::kdl_oracle)
  add_library(holotrack::kdl_oracle INTERFACE IMPORTED)
  find_library(HOLOTRACK_KDL_LIBRARY orocos-kdl)
  set_target_properties(holotrack::kdl_oracle PROPERTIES
    INTERFACE_LINK_LIBRARIES "${HOLOTRACK_KDL_PARSER_LIBRARY};${HOLOTRACK_KDL_LIBRARY};urdfdom::urdfdom_model"
    INTERFACE_INCLUDE_DIRECTORIES "${HOLOTRACK_KDL_PARSER_INCLUDE};${orocos_kdl_INCLUDE_DIRS}"
    INTERFACE_COMPILE_DEFINITIONS "HOLOTRACK_HAVE_KDL=1")
endif()
