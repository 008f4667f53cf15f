# HOLOTRACK_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer on every target of the tree.
# HOLOTRACK_BUILD_FUZZERS=ON (clang only): the same plus libFuzzer's coverage instrumentation, and fuzz/.
# The flags are directory-wide (add_compile_options/add_link_options before any target), so the library,
# the CLI, the test executables and tests/support all carry them; a UB report aborts the process.
if(HOLOTRACK_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HOLOTRACK_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(HOLOTRACK_SANITIZE ON)
endif()
if(HOLOTRACK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
