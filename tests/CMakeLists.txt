find_package(GTest REQUIRED)
include(GoogleTest)

# KDL with kdl_parser: an independent implementation of FK and Jacobians (test oracle, benchmark peer).
include(${PROJECT_SOURCE_DIR}/cmake/FindKdlOracle.cmake)

# tests/support: shared fixtures (models, random chains).
file(GLOB HOLOTRACK_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(holotrack_test_support STATIC ${HOLOTRACK_TEST_SUPPORT})
target_include_directories(holotrack_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(holotrack_test_support PUBLIC holotrack GTest::gtest urdfdom::urdfdom_model)
if(TARGET holotrack::kdl_oracle)
  target_link_libraries(holotrack_test_support PUBLIC holotrack::kdl_oracle)
endif()
target_compile_definitions(holotrack_test_support PUBLIC
  HOLOTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HOLOTRACK_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/../shared/reference"
  HOLOTRACK_CLI_PATH="$<TARGET_FILE:holotrack_cli>")

# One test executable per concept folder (tests/<concept>/*_test.cpp -> holotrack_<concept>_tests).
file(GLOB HOLOTRACK_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${HOLOTRACK_TEST_DIRS})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(concept ${dir} NAME)
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  if(NOT sources)
    continue()
  endif()
  set(target holotrack_${concept}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE holotrack_test_support holotrack_warnings GTest::gtest_main
    yaml-cpp nlohmann_json::nlohmann_json NLopt::nlopt)
  add_dependencies(${target} holotrack_cli)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()

# The stagewise pass and working-set solve of bench/support (docs/performance.md, "A stagewise QP at these sizes")
# are checked here, so a wrong one fails the suite rather than waiting for someone to run the benchmark.
target_sources(holotrack_solvers_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench/support/riccati_pass.cpp
  ${PROJECT_SOURCE_DIR}/bench/support/stage_kkt.cpp)
target_include_directories(holotrack_solvers_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)

# The house format (tests/format/check_format.py): clang-format as .clang-format says, no line over 120 characters.
find_program(HOLOTRACK_CLANG_FORMAT NAMES clang-format-14 clang-format REQUIRED)
add_test(NAME format_check COMMAND ${HOLOTRACK_CHECK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/format/check_format.py
  ${HOLOTRACK_CLANG_FORMAT} ${PROJECT_SOURCE_DIR})
