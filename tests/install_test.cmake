# Install + link test (cmake -P script, used by tests/extra_tests.cmake): installs the built
# ikopt into a fresh prefix, configures and builds examples/link_as_backend against it with
# find_package(ikopt CONFIG REQUIRED), and runs the example (exit 0 only if it converged).
#   -DBUILD_DIR=<ikopt build tree> -DSOURCE_DIR=<ikopt source tree> -DWORK_DIR=<scratch dir>
#   -DCONFIG=<build type> -DCXX=<C++ compiler> -DCXX_FLAGS=<extra flags, e.g. sanitizers>
#   -DUR5E_URDF=<the shared UR5e model>: the example's second run; if the file is absent,
#   every other step still runs and the script ends with "SKIPPED: models not found: <path>
#   (set IKOPT_MODELS_DIR)", which the test's SKIP_REGULAR_EXPRESSION reports as skipped.
cmake_minimum_required(VERSION 3.16)
set(prefix "${WORK_DIR}/prefix")
set(example_build "${WORK_DIR}/example-build")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${what}: exit ${rc}\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (exit code ${rc})")
  endif()
endfunction()

run("install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}" --config "${CONFIG}")
# The headers keep the tree's include paths under include/ikopt/<module>/.
foreach(h solver/solver.h io/urdf_loader.h objectives/pose_goal.h skeleton/skeleton.h
          character/motion_edit.h render/svg.h common/expected.h)
  if(NOT EXISTS "${prefix}/include/ikopt/${h}")
    message(FATAL_ERROR "installed header missing: include/ikopt/${h}")
  endif()
endforeach()
# Only the public API is installed: no internal header (backends, the private JSON layer, ...;
# CMakeLists.txt's IKOPT_PUBLIC_HEADERS decides), and every header an installed header includes
# is installed too, so a consumer never needs the source tree.
string(REPLACE "|" ";" internal "${INTERNAL_HEADERS}")
list(LENGTH internal n_internal)
if(n_internal EQUAL 0)
  message(FATAL_ERROR "no internal headers passed (-DINTERNAL_HEADERS): the check would be empty")
endif()
foreach(h ${internal})
  if(EXISTS "${prefix}/include/ikopt/${h}")
    message(FATAL_ERROR "internal header installed: include/ikopt/${h}")
  endif()
endforeach()
file(GLOB_RECURSE installed RELATIVE "${prefix}/include/ikopt" "${prefix}/include/ikopt/*.h")
foreach(h ${installed})
  file(STRINGS "${prefix}/include/ikopt/${h}" includes REGEX "^#include \"[^\"]+\"")
  foreach(line ${includes})
    string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" inc "${line}")
    if(NOT EXISTS "${prefix}/include/ikopt/${inc}")
      message(FATAL_ERROR "installed header ${h} includes ${inc}, which is not installed")
    endif()
  endforeach()
endforeach()
message(STATUS "installed headers: ${installed}")
# No installed header may include a backend (Ceres, NLopt) or nlohmann_json, except the
# explicitly opt-in headers documented as needing Ceres (listed here).
set(opt_in_headers objectives/autodiff_goal.h)
file(GLOB_RECURSE headers RELATIVE "${prefix}/include/ikopt" "${prefix}/include/ikopt/*.h")
foreach(h ${headers})
  if(h IN_LIST opt_in_headers)
    continue()
  endif()
  file(STRINGS "${prefix}/include/ikopt/${h}" bad REGEX "#include [<\"](ceres/|nlopt|nlohmann/)")
  if(bad)
    message(FATAL_ERROR "installed header ${h} includes a private dependency: ${bad}")
  endif()
endforeach()

run("configure example" "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/examples/link_as_backend"
  -B "${example_build}" "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_BUILD_TYPE=${CONFIG}"
  "-DCMAKE_CXX_COMPILER=${CXX}" "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
run("build example" "${CMAKE_COMMAND}" --build "${example_build}" --config "${CONFIG}")
run("run example (default model)" "${example_build}/link_as_backend")
if(NOT EXISTS "${UR5E_URDF}")
  message("SKIPPED: models not found: ${UR5E_URDF} (set IKOPT_MODELS_DIR)")
  return()
endif()
run("run example (UR5e URDF)" "${example_build}/link_as_backend" "${UR5E_URDF}" tool0)
