cmake_minimum_required(VERSION 3.25)
project(holotrack VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HOLOTRACK_BUILD_TESTS "Build the test suite" ON)
option(HOLOTRACK_BUILD_BENCHMARKS "Build the benchmarks" ON)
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
  $<INSTALL_INTERFACE:include>)
target_link_libraries(holotrack
  PUBLIC Eigen3::Eigen
  PRIVATE holotrack_warnings urdfdom::urdfdom_model yaml-cpp nlohmann_json::nlohmann_json NLopt::nlopt Qhull::qhull_r mujoco::mujoco fcl)
target_compile_definitions(holotrack PUBLIC HOLOTRACK_VERSION="${PROJECT_VERSION}")

file(GLOB HOLOTRACK_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/holotrack/*.cpp)
add_executable(holotrack_cli ${HOLOTRACK_APP_SOURCES})
set_target_properties(holotrack_cli PROPERTIES OUTPUT_NAME holotrack)
target_link_libraries(holotrack_cli PRIVATE holotrack holotrack_warnings CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp)
# The report script (scripts/report, matplotlib): the build-tree CLI runs the source tree's copy; an installed CLI
# finds its own under share/holotrack/report (apps/holotrack/report_command.hpp).
target_compile_definitions(holotrack_cli PRIVATE
  HOLOTRACK_REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/report/holotrack_report.py")

if(HOLOTRACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HOLOTRACK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# ROS 1 nodes: HOLOTRACK_BUILD_ROS=AUTO (on when Debian's ROS packages are found), ON or OFF (ros/CMakeLists.txt).
add_subdirectory(ros)
option(HOLOTRACK_BUILD_PYTHON "Build the Python module (python/)" ON)
if(HOLOTRACK_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(HOLOTRACK_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

install(TARGETS holotrack holotrack_cli)
install(DIRECTORY include/ DESTINATION include)
install(DIRECTORY scripts/report/ DESTINATION share/holotrack/report FILES_MATCHING PATTERN "*.py")
