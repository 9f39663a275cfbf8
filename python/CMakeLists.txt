# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#
# The Python package `ikopt` (docs/python.md): the extension module _ikopt (pybind11 + numpy)
# and the pure-Python files of python/ikopt/, assembled in ${CMAKE_BINARY_DIR}/python/ikopt so
# that `PYTHONPATH=build/release/python python3 -c "import ikopt"` works after a build.
# The top-level CMakeLists.txt found Python3 (Interpreter, Development.Module) and pybind11.

set(IKOPT_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/ikopt)

pybind11_add_module(_ikopt MODULE NO_EXTRAS
  src/module.cc src/convert.cc src/skeleton_bindings.cc src/goal_bindings.cc
  src/solver_bindings.cc src/chain_ik.cc src/chain_bindings.cc src/python_goal.cc src/bvh_bindings.cc
  src/retarget_bindings.cc
  src/collision_bindings.cc)
target_link_libraries(_ikopt PRIVATE ikopt::ikopt)
target_compile_options(_ikopt PRIVATE ${IKOPT_WARNINGS})
target_compile_definitions(_ikopt PRIVATE IKOPT_VERSION="${PROJECT_VERSION}")
# libikopt.a is compiled with default visibility (it is also installed for C++ users): without
# this, every call between its functions inside the module goes through the PLT and every
# global through the GOT, as the dynamic linker may interpose them. The module exports only
# PyInit__ikopt, so the symbols it takes from the static libraries are made local and bound at
# link time (measured in docs/python.md: the batch loop ran 5-13 % slower than the same C++
# call in an executable without it).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE)
  target_link_options(_ikopt PRIVATE "LINKER:--exclude-libs,ALL" "LINKER:-Bsymbolic")
endif()
set_target_properties(_ikopt PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${IKOPT_PYTHON_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The pure-Python part of the package, copied next to the module (re-copied when it changes).
file(GLOB IKOPT_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ikopt/*.py)
foreach(f ${IKOPT_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${IKOPT_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()

# Where the tests find the program, the models and the bench reference (build tree only).
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/python/ikopt_build_info.json CONTENT
"{\"source_dir\": \"${PROJECT_SOURCE_DIR}\", \"models_dir\": \"${IKOPT_MODELS_DIR}\",
 \"cli\": \"$<$<TARGET_EXISTS:ikopt_cli>:$<TARGET_FILE:ikopt_cli>>\",
 \"bench_reference\": \"$<$<TARGET_EXISTS:ikopt_py_bench_reference>:$<TARGET_FILE:ikopt_py_bench_reference>>\",
 \"batch_reference\": \"$<$<TARGET_EXISTS:ikopt_py_batch_reference>:$<TARGET_FILE:ikopt_py_batch_reference>>\"}
")

# A test helper: runs bench/harness.h's RunBench and prints its targets and answers exactly
# (hex floats), so that python/tests can check ChainIK against the harness bit for bit.
if(TARGET ikopt_bench)
  add_executable(ikopt_py_bench_reference tests/bench_reference.cc)
  target_link_libraries(ikopt_py_bench_reference PRIVATE ikopt_bench ikopt::ikopt)
  target_compile_options(ikopt_py_bench_reference PRIVATE ${IKOPT_WARNINGS})
  set_target_properties(ikopt_py_bench_reference PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
endif()

# The C++ side of python/bench/overhead.py: ChainIk::Solve in a loop, SolveBatch and
# ChainIk::SolveMany on the same targets, without Python.
if(IKOPT_BUILD_BENCH OR IKOPT_BUILD_TESTS)
  add_executable(ikopt_py_batch_reference bench/batch_reference.cc src/chain_ik.cc)
  target_link_libraries(ikopt_py_batch_reference PRIVATE ikopt::ikopt)
  target_compile_options(ikopt_py_batch_reference PRIVATE ${IKOPT_WARNINGS})
  set_target_properties(ikopt_py_batch_reference PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
endif()

# Install: the package into a site directory under the prefix.
set(IKOPT_PYTHON_INSTALL_DIR
  "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
  CACHE STRING "Where `cmake --install` puts the ikopt Python package (relative to the prefix)")
install(TARGETS _ikopt LIBRARY DESTINATION ${IKOPT_PYTHON_INSTALL_DIR}/ikopt)
install(FILES ${IKOPT_PYTHON_FILES} DESTINATION ${IKOPT_PYTHON_INSTALL_DIR}/ikopt)
