# libFuzzer targets (clang only): configure with the "fuzz" preset, e.g.
#   cmake --preset fuzz && cmake --build --preset fuzz
#   build/fuzz/tests/fuzz/fuzz_urdf -max_total_time=60 tests/fuzz/corpus/urdf
# The library is instrumented for coverage (-fsanitize=fuzzer-no-link) and, with the rest of
# the tree, built with IKOPT_SANITIZE=address,undefined; only the fuzz executables link the
# libFuzzer driver (-fsanitize=fuzzer). A crashing input found here goes to
# tests/data/fuzz_regressions/<target>/, which tests/fuzz_regression_test.cc replays.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "IKOPT_BUILD_FUZZERS needs clang (libFuzzer); use the 'fuzz' preset")
endif()
if(NOT IKOPT_SANITIZE MATCHES "address")
  message(FATAL_ERROR "IKOPT_BUILD_FUZZERS needs IKOPT_SANITIZE=address,undefined (preset 'fuzz')")
endif()

target_compile_options(ikopt PRIVATE -fsanitize=fuzzer-no-link)

set(_fuzzers fuzz_urdf fuzz_bvh)
# The goal-file reader (io/goal_file.cc) may land after the fuzzers: build its fuzzer once it is.
if(EXISTS ${PROJECT_SOURCE_DIR}/io/goal_file.cc)
  list(APPEND _fuzzers fuzz_goal_file)
endif()

foreach(f ${_fuzzers})
  add_executable(${f} ${f}.cc)
  target_link_libraries(${f} PRIVATE ikopt::ikopt nlohmann_json::nlohmann_json)
  target_include_directories(${f} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${f} PRIVATE -fsanitize=fuzzer ${IKOPT_WARNINGS})
  target_link_options(${f} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzzers DEPENDS ${_fuzzers})
