cmake_minimum_required(VERSION 3.25)
# The one version number (include/holotrack/version.hpp says where else it appears).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/VERSION HOLOTRACK_VERSION_TEXT LIMIT_COUNT 1)
project(holotrack VERSION ${HOLOTRACK_VERSION_TEXT} LANGUAGES CXX)
file(READ ${PROJECT_SOURCE_DIR}/package.xml HOLOTRACK_PACKAGE_XML)
string(REGEX MATCH "<version>([^<]*)</version>" _ "${HOLOTRACK_PACKAGE_XML}")
if(NOT CMAKE_MATCH_1 STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "package.xml has version '${CMAKE_MATCH_1}', VERSION has '${PROJECT_VERSION}': make them equal")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# In a catkin workspace (this repository under src/, `catkin_make`), holotrack is the catkin package of
# package.xml: the library, the CLI and the ROS nodes, without the suite, benchmarks and Python module unless
# asked for (ros/catkin.cmake).
set(HOLOTRACK_DEVELOPER_PARTS ON)
if(CATKIN_TOPLEVEL)
  set(HOLOTRACK_DEVELOPER_PARTS OFF)
endif()
option(HOLOTRACK_BUILD_TESTS "Build the test suite" ${HOLOTRACK_DEVELOPER_PARTS})
option(HOLOTRACK_BUILD_BENCHMARKS "Build the benchmarks" ${HOLOTRACK_DEVELOPER_PARTS})
if(CATKIN_TOPLEVEL)
  include(${PROJECT_SOURCE_DIR}/ros/catkin.cmake)
endif()
option(HOLOTRACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HOLOTRACK_NATIVE "Tune for the build machine (-march=native)" OFF)
option(HOLOTRACK_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang only; implies the sanitizers)" OFF)

# Sanitizers apply to every target of the tree (library, CLI, tests and their support libraries):
# a translation unit built without them next to ones built with them breaks ASan's allocator pairing.
include(${PROJECT_SOURCE_DIR}/cmake/Sanitizers.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(NLopt REQUIRED)
find_package(Qhull REQUIRED)
find_package(mujoco REQUIRED)
find_package(fcl REQUIRED)  # Debian libfcl-dev: distances between shapes (src/geometry)

add_library(holotrack_warnings INTERFACE)
target_compile_options(holotrack_warnings INTERFACE -Wall -Wextra -Wpedantic -Wswitch -Wshadow -Wnon-virtual-dtor)
if(HOLOTRACK_NATIVE)
  target_compile_options(holotrack_warnings INTERFACE -march=native)
endif()

# One library: every src/<concept>/*.cpp. Files are collected so that adding a concept needs no CMake edit.
file(GLOB_RECURSE HOLOTRACK_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(holotrack ${HOLOTRACK_SOURCES})
add_library(holotrack::holotrack ALIAS holotrack)
target_include_directories(holotrack PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Public: what the installed headers include (Eigen; yaml-cpp in io/yaml_reader.hpp). The rest is private, and
# the installed package finds it again for the static library's link (cmake/holotrackConfig.cmake.in).
target_link_libraries(holotrack
  PUBLIC Eigen3::Eigen yaml-cpp
  PRIVATE $<BUILD_INTERFACE:holotrack_warnings> urdfdom::urdfdom_model nlohmann_json::nlohmann_json NLopt::nlopt
          Qhull::qhull_r mujoco::mujoco fcl)
target_compile_definitions(holotrack PRIVATE HOLOTRACK_VERSION="${PROJECT_VERSION}")
# A control step allocates nothing (docs/architecture.md): Eigen packs the blocks of a matrix product on the stack
# up to this many bytes and on the heap beyond. 2 MiB keeps the products of every program of up to 512 variables
# (N x dof, control::kAllocationFreeVariables; Baxter at N = 50 packs 0.98 MB) on the stack. Public, so that every
# translation unit that inlines Eigen's products agrees on it.
target_compile_definitions(holotrack PUBLIC EIGEN_STACK_ALLOCATION_LIMIT=2097152)

file(GLOB HOLOTRACK_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/holotrack/*.cpp)
add_executable(holotrack_cli ${HOLOTRACK_APP_SOURCES})
set_target_properties(holotrack_cli PROPERTIES OUTPUT_NAME holotrack)
target_link_libraries(holotrack_cli PRIVATE holotrack holotrack_warnings CLI11::CLI11 nlohmann_json::nlohmann_json
  yaml-cpp)
# The report script (scripts/report, matplotlib): the build-tree CLI runs the source tree's copy; an installed CLI
# finds its own under share/holotrack/report (apps/holotrack/report_command.hpp).
target_compile_definitions(holotrack_cli PRIVATE
  HOLOTRACK_REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/report/holotrack_report.py")

if(HOLOTRACK_BUILD_TESTS)
  # The interpreter of the check scripts (format, benchmark commands): Debian's, else the one CMake finds.
  if(EXISTS /usr/bin/python3)
    set(HOLOTRACK_CHECK_PYTHON /usr/bin/python3)
  else()
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
    set(HOLOTRACK_CHECK_PYTHON ${Python3_EXECUTABLE})
  endif()
  enable_testing()
  add_subdirectory(tests)
endif()
if(HOLOTRACK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# ROS 1 nodes: HOLOTRACK_BUILD_ROS=AUTO (on when Debian's ROS packages are found), ON or OFF (ros/CMakeLists.txt).
add_subdirectory(ros)
option(HOLOTRACK_BUILD_PYTHON "Build the Python module (python/)" ${HOLOTRACK_DEVELOPER_PARTS})
if(HOLOTRACK_BUILD_PYTHON)
  add_subdirectory(python)
  if(HOLOTRACK_BUILD_TESTS AND NOT HOLOTRACK_SANITIZE)
    add_subdirectory(tests/package ${PROJECT_BINARY_DIR}/tests/package)  # the installed package, pip, catkin
  endif()
endif()
if(HOLOTRACK_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# The installed tree: the CLI, the report script, and the CMake package holotrack::holotrack
# (find_package(holotrack CONFIG); examples/cpp is a project that uses it).
install(TARGETS holotrack_cli)
install(DIRECTORY scripts/report/ DESTINATION ${CMAKE_INSTALL_DATADIR}/holotrack/report FILES_MATCHING PATTERN "*.py"
        PATTERN "*.js" PATTERN "*.css" PATTERN "*.html")
include(${PROJECT_SOURCE_DIR}/cmake/Package.cmake)
