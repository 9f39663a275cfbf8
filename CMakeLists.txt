cmake_minimum_required(VERSION 3.25)
project(ikopt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(IKOPT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(IKOPT_BUILD_BENCH "Build the benchmarks (Google Benchmark, KDL)" ON)
option(IKOPT_BUILD_TOOLS "Build the ikopt command-line program" ON)
option(IKOPT_BUILD_FUZZERS "Build libFuzzer targets (clang only)" OFF)
set(IKOPT_SANITIZE "" CACHE STRING "Sanitizers: '', 'address,undefined' or 'thread'")
# The real models the tests and benchmarks run on (Panda, UR5e, iiwa14, Atlas, the CMU clip):
# public data this project did not write, kept outside the repository in ../shared/models. Tests
# that need a model missing here are reported as skipped, with the path they looked for.
set(IKOPT_MODELS_DIR "${PROJECT_SOURCE_DIR}/../shared/models" CACHE PATH
  "Folder of the shared test models (panda/, ur5e/, iiwa14/, atlas/, bvh_cmu/)")
get_filename_component(IKOPT_MODELS_DIR "${IKOPT_MODELS_DIR}" REALPATH)

if(IKOPT_SANITIZE)
  # Optimisation and debug info come from the build type (the asan and tsan presets: -O1 -g1
  # with assertions on, which compiles 2.4x faster than -O2 -g and keeps file:line traces).
  add_compile_options(-fsanitize=${IKOPT_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${IKOPT_SANITIZE})
  # Under __SANITIZE_ADDRESS__ Eigen switches to its own aligned malloc (a header in front of
  # each block), while the prebuilt Eigen users we link (Orocos KDL, Ceres) use plain malloc:
  # a vector allocated inside KDL and resized by our instantiation of the same Eigen template
  # is then freed with the wrong free (ASan: heap-buffer-overflow in handmade_aligned_free).
  # glibc's malloc, and ASan's, return 16-byte aligned blocks on 64-bit Linux, which is all
  # Eigen needs without AVX: keep the plain malloc path, as in every other build. The
  # definition is PUBLIC on the library (below), so the tests, the tools and a consumer of an
  # installed sanitizer build get it too.
endif()

include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(urdfdom REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# collision/: mesh files (assimp) reduced to convex hulls (reentrant qhull); both private.
find_package(assimp REQUIRED)
find_package(Qhull REQUIRED)
# io/collision_loader.cc: SRDF files (TinyXML, which urdfdom already uses).
find_path(IKOPT_TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(IKOPT_TINYXML_LIBRARY tinyxml REQUIRED)
# skeleton/sin_cos.cc: the joint angles' sines and cosines, two at a time (SLEEF, libsleef-dev).
# Optional: without it (or with IKOPT_USE_SLEEF=OFF) the kinematics call the C library's sincos.
option(IKOPT_USE_SLEEF "Vectorised sincos in the forward kinematics (SLEEF), when found" ON)
set(IKOPT_WITH_SLEEF OFF)
if(IKOPT_USE_SLEEF)
  find_path(IKOPT_SLEEF_INCLUDE_DIR sleef.h)
  find_library(IKOPT_SLEEF_LIBRARY sleef)
  if(IKOPT_SLEEF_INCLUDE_DIR AND IKOPT_SLEEF_LIBRARY)
    set(IKOPT_WITH_SLEEF ON)
  endif()
endif()
message(STATUS "ikopt: SLEEF sincos in the kinematics: ${IKOPT_WITH_SLEEF}")

set(IKOPT_WARNINGS -Wall -Wextra -Wpedantic)

# ---- the library --------------------------------------------------------------------------
# One concept per file; each module folder contributes its sources.
set(IKOPT_MODULES common skeleton collision objectives constraints solver character render io)
set(IKOPT_SOURCES "")
set(IKOPT_HEADERS "")
foreach(m ${IKOPT_MODULES})
  file(GLOB _src CONFIGURE_DEPENDS ${m}/*.cc)
  file(GLOB _hdr CONFIGURE_DEPENDS ${m}/*.h)
  list(APPEND IKOPT_SOURCES ${_src})
  list(APPEND IKOPT_HEADERS ${_hdr})
endforeach()

# The embedded default model: the project's own Panda URDF, written from Franka's published
# kinematic parameters (data/default_model/panda.urdf says where each number comes from).
set(IKOPT_DEFAULT_MODEL ${CMAKE_CURRENT_SOURCE_DIR}/data/default_model/panda.urdf)
file(READ ${IKOPT_DEFAULT_MODEL} IKOPT_DEFAULT_MODEL_TEXT)
configure_file(io/default_model.cc.in ${CMAKE_CURRENT_BINARY_DIR}/generated/default_model.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${IKOPT_DEFAULT_MODEL})
# The default segment-mass table (bone names are data: de Leva 1996 on CMU bone names).
set(IKOPT_DEFAULT_MASS_TABLE ${CMAKE_CURRENT_SOURCE_DIR}/data/masses/de_leva_cmu.json)
file(READ ${IKOPT_DEFAULT_MASS_TABLE} IKOPT_DEFAULT_MASS_TABLE_TEXT)
configure_file(io/default_mass_table.cc.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/default_mass_table.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${IKOPT_DEFAULT_MASS_TABLE})

add_library(ikopt ${IKOPT_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/generated/default_model.cc
  ${CMAKE_CURRENT_BINARY_DIR}/generated/default_mass_table.cc)
add_library(ikopt::ikopt ALIAS ikopt)
target_include_directories(ikopt PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ikopt>)
target_link_libraries(ikopt PUBLIC Eigen3::Eigen
  PRIVATE Ceres::ceres NLopt::nlopt urdfdom::urdfdom_model console_bridge::console_bridge
  nlohmann_json::nlohmann_json assimp::assimp Qhull::qhull_r ${IKOPT_TINYXML_LIBRARY})
target_include_directories(ikopt SYSTEM PRIVATE ${IKOPT_TINYXML_INCLUDE_DIR})
if(IKOPT_WITH_SLEEF)
  target_link_libraries(ikopt PRIVATE ${IKOPT_SLEEF_LIBRARY})
  target_include_directories(ikopt SYSTEM PRIVATE ${IKOPT_SLEEF_INCLUDE_DIR})
  set_source_files_properties(skeleton/sin_cos.cc PROPERTIES COMPILE_DEFINITIONS IKOPT_HAVE_SLEEF=1)
endif()
target_compile_options(ikopt PRIVATE ${IKOPT_WARNINGS})
set_target_properties(ikopt PROPERTIES EXPORT_NAME ikopt)
if(IKOPT_SANITIZE)
  target_compile_definitions(ikopt PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# ---- install + package config -------------------------------------------------------------
include(CMakePackageConfigHelpers)
# The public API: the headers a user includes, and the headers they include — nothing else is
# installed (docs/api.md lists them by module). Every other header of a module is internal
# (backends, the private JSON layer, helpers); tests/install_test.cmake checks that none of them
# is installed and that every include of an installed header is installed too.
set(IKOPT_PUBLIC_HEADERS
  common/expected.h
  skeleton/ids.h skeleton/skeleton.h skeleton/kinematics.h
  collision/shape.h collision/distance.h collision/collision_model.h collision/link_distance.h
  collision/allowed_pairs.h collision/mesh_hull.h
  objectives/objective.h objectives/frame_goal.h objectives/check.h objectives/so3.h
  objectives/jacobian_ops.h
  objectives/gradient_check.h objectives/autodiff_goal.h objectives/convex_hull.h
  objectives/position_goal.h objectives/orientation_goal.h objectives/pose_goal.h
  objectives/vector_pair_orientation_goal.h objectives/aim_goal.h objectives/direction_goal.h
  objectives/line_goal.h objectives/plane_goal.h objectives/half_space_goal.h
  objectives/distance_goal.h objectives/banded_goal.h objectives/support_polygon_goal.h
  objectives/posture_goal.h objectives/smoothness_goal.h objectives/joint_limit_avoidance_goal.h
  objectives/collision_goal.h
  constraints/joint_bounds.h constraints/linear_constraints.h
  solver/problem.h solver/solver_options.h solver/solve_result.h solver/solver.h
  solver/solver_names.h solver/batch.h solver/local_solver.h solver/problem_evaluator.h
  solver/backends.h solver/level_refinement.h
  character/motion.h character/figure.h character/figure_masses.h character/figure_limits.h
  character/bone_capsules.h
  character/foot_contacts.h character/support_polygon.h character/motion_edit_spec.h
  character/motion_edit.h character/retarget_spec.h character/retarget.h
  render/svg.h render/stick_figure.h render/solve_picture.h render/motion_edit_picture.h
  render/retarget_picture.h
  render/plot_colors.h render/line_plot.h render/bar_chart.h
  io/urdf_loader.h io/default_model.h io/bvh.h io/bvh_limits.h io/goal_file.h
  io/animation_file.h io/animation_stats.h io/atomic_file.h io/mass_table_file.h
  io/collision_loader.h io/retarget_map_file.h io/retarget_motion_file.h io/retarget_stats.h)
set(IKOPT_INTERNAL_HEADERS "")
foreach(h ${IKOPT_HEADERS})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${h})
  if(NOT rel IN_LIST IKOPT_PUBLIC_HEADERS)
    list(APPEND IKOPT_INTERNAL_HEADERS ${rel})
  endif()
endforeach()
foreach(rel ${IKOPT_PUBLIC_HEADERS})
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${rel})
    message(FATAL_ERROR "IKOPT_PUBLIC_HEADERS names ${rel}, which does not exist")
  endif()
  get_filename_component(dir ${rel} DIRECTORY)
  install(FILES ${rel} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ikopt/${dir})
endforeach()
install(TARGETS ikopt EXPORT ikoptTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT ikoptTargets NAMESPACE ikopt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ikopt)
configure_package_config_file(cmake/ikoptConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ikoptConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ikopt)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ikoptConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ikoptConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/ikoptConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ikopt)

# ---- program, tests, benchmarks -----------------------------------------------------------
if(IKOPT_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(IKOPT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # Custom goals, built in-tree and run as a test (also builds against an installed ikopt).
  add_subdirectory(examples/custom_objective)
endif()
# The lecture's character-IK cases: a program, and a library tests/character_cases_test links.
add_subdirectory(examples/character)
# bench/ also holds the harness library (ikopt_bench) that `ikopt bench` and its tests link.
if(IKOPT_BUILD_BENCH OR IKOPT_BUILD_TOOLS OR IKOPT_BUILD_TESTS)
  add_subdirectory(bench)
endif()
if(IKOPT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# ---- Python package (python/, docs/python.md) ---------------------------------------------
# ON by default when Debian's /usr/bin/python3 (or -DPython3_EXECUTABLE) and pybind11 are found;
# OFF by default in sanitizer builds (an instrumented module cannot be imported by a plain
# interpreter). -DIKOPT_PYTHON=OFF skips the search and the package.
if(NOT DEFINED IKOPT_PYTHON OR IKOPT_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
endif()
set(_ikopt_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND AND NOT IKOPT_SANITIZE)
  set(_ikopt_python_default ON)
endif()
option(IKOPT_PYTHON "Build the Python package (pybind11 + numpy)" ${_ikopt_python_default})
if(IKOPT_PYTHON)
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR "IKOPT_PYTHON=ON needs Python3 (Interpreter, Development.Module) and "
                        "pybind11 (Debian: python3-dev pybind11-dev)")
  endif()
  add_subdirectory(python)
endif()
