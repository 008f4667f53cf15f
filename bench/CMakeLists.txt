find_package(benchmark REQUIRED)
# KDL with kdl_parser: an independent implementation of FK and Jacobians (test oracle, benchmark peer).
include(${PROJECT_SOURCE_DIR}/cmake/FindKdlOracle.cmake)

# One benchmark executable per bench/*.cpp topic; bench/support holds shared fixtures.
file(GLOB HOLOTRACK_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
file(GLOB HOLOTRACK_BENCH_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
if(HOLOTRACK_BENCH_SUPPORT)
  add_library(holotrack_bench_support STATIC ${HOLOTRACK_BENCH_SUPPORT})
  target_link_libraries(holotrack_bench_support PUBLIC holotrack benchmark::benchmark)
  target_include_directories(holotrack_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(holotrack_bench_support PUBLIC HOLOTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
foreach(src ${HOLOTRACK_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE holotrack holotrack_warnings benchmark::benchmark NLopt::nlopt)
  target_compile_definitions(${name} PRIVATE HOLOTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET holotrack_bench_support)
    target_link_libraries(${name} PRIVATE holotrack_bench_support)
  endif()
  if(TARGET holotrack::kdl_oracle)
    target_link_libraries(${name} PRIVATE holotrack::kdl_oracle)
  endif()
endforeach()

# Ipopt (Debian's coinor-libipopt-dev, a benchmark-only peer): the receding-horizon program solved by Ipopt beside
# holotrack's SQP (bench/peers/ipopt_horizon_bench.cpp).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
endif()
if(IPOPT_FOUND AND TARGET holotrack_bench_support)
  add_executable(ipopt_horizon_bench peers/ipopt_horizon_bench.cpp peers/ipopt_program.cpp)
  target_link_libraries(ipopt_horizon_bench PRIVATE holotrack holotrack_bench_support holotrack_warnings
                        benchmark::benchmark PkgConfig::IPOPT)
else()
  message(STATUS "holotrack: no Ipopt (coinor-libipopt-dev), no ipopt_horizon_bench")
endif()

# Every benchmark command quoted in README.md, docs/ and the benchmarks' comments selects a benchmark of the binary
# it names (bench/check/check_bench_commands.py).
if(HOLOTRACK_BUILD_TESTS)
  set(HOLOTRACK_BENCH_EXECUTABLES)
  foreach(src ${HOLOTRACK_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    list(APPEND HOLOTRACK_BENCH_EXECUTABLES $<TARGET_FILE:${name}>)
  endforeach()
  if(TARGET ipopt_horizon_bench)
    list(APPEND HOLOTRACK_BENCH_EXECUTABLES $<TARGET_FILE:ipopt_horizon_bench>)
  endif()
  add_test(NAME bench_commands
    COMMAND ${HOLOTRACK_CHECK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check/check_bench_commands.py ${PROJECT_SOURCE_DIR}
    ${HOLOTRACK_BENCH_EXECUTABLES} --optional ipopt_horizon_bench)
endif()
