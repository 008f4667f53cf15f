find_package(GTest REQUIRED)
include(GoogleTest)

# KDL with kdl_parser: an independent implementation of FK and Jacobians (test oracle, benchmark peer).
include(${PROJECT_SOURCE_DIR}/cmake/FindKdlOracle.cmake)

# Every tests/<concept>/*_test.cpp joins one test executable; tests/support holds shared helpers.
file(GLOB_RECURSE HOLOTRACK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB_RECURSE HOLOTRACK_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_executable(holotrack_tests ${HOLOTRACK_TEST_SOURCES} ${HOLOTRACK_TEST_SUPPORT})
target_include_directories(holotrack_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(holotrack_tests PRIVATE holotrack holotrack_warnings GTest::gtest GTest::gtest_main
  urdfdom::urdfdom_model yaml-cpp nlohmann_json::nlohmann_json NLopt::nlopt)
target_compile_definitions(holotrack_tests PRIVATE
  HOLOTRACK_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/../shared/reference"
  HOLOTRACK_CLI_PATH="$<TARGET_FILE:holotrack_cli>")
if(TARGET holotrack::kdl_oracle)
  target_link_libraries(holotrack_tests PRIVATE holotrack::kdl_oracle)
endif()
add_dependencies(holotrack_tests holotrack_cli)
gtest_discover_tests(holotrack_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
