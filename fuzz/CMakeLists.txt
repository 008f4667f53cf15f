# libFuzzer targets (clang only): fuzz_urdf (model::parse_urdf) and fuzz_scenario (io::load_scenario).
# The whole tree is built with -fsanitize=fuzzer-no-link,address,undefined (cmake/Sanitizers.cmake) so that the
# parsers are coverage-instrumented; scripts/fuzz.sh builds and runs them on the seed corpus in fuzz/corpus/.
foreach(name urdf scenario)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE holotrack holotrack_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE HOLOTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
