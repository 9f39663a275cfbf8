find_package(GTest REQUIRED)
find_package(orocos_kdl REQUIRED)
include(GoogleTest)

# Shared test helpers (model fixtures, finite-difference checker).
add_library(ikopt_test_support STATIC support/test_support.cc)
target_include_directories(ikopt_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(ikopt_test_support PUBLIC ikopt::ikopt GTest::gtest ${orocos_kdl_LIBRARIES}
  urdfdom::urdfdom_model)
target_compile_definitions(ikopt_test_support PUBLIC
  IKOPT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  IKOPT_MODELS_DIR="${IKOPT_MODELS_DIR}"
  IKOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IKOPT_BINARY_DIR="${PROJECT_BINARY_DIR}")

# One executable per *_test.cc file (one suite per module concept).
# Suites that exercise threads carry the CTest label `threads` instead of `unit`: the "tsan"
# preset builds and runs only those (ctest -L threads).
set(IKOPT_THREAD_TESTS threads_test batch_test determinism_test collision_threads_test)
file(GLOB IKOPT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${IKOPT_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ikopt_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_options(${name} PRIVATE ${IKOPT_WARNINGS})
  set(_label unit)
  if(name IN_LIST IKOPT_THREAD_TESTS)
    set(_label threads)
  endif()
  # A test that calls GTEST_SKIP (a shared model is absent: IKOPT_SKIP_WITHOUT_MODELS) prints
  # "[  SKIPPED ]" and exits 0; CTest reports it as skipped, not passed.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${_label}
    SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endforeach()

# Extra CTest entries (install + link test, CLI tests) live in their own file.
include(${CMAKE_CURRENT_SOURCE_DIR}/extra_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/viewer_tests.cmake)  # ikopt view / serve, browser tests

# The character-IK lecture cases test links the cases library (examples/character).
if(TARGET character_cases_test)
  target_link_libraries(character_cases_test PRIVATE ikopt_character_cases)
endif()

# The bench harness test links the harness library (bench/CMakeLists.txt).
if(TARGET bench_harness_test)
  target_link_libraries(bench_harness_test PRIVATE ikopt_bench)
endif()

# The Ceres test solves the scaling study's Y trees (bench/scaling.h).
if(TARGET ceres_solver_test)
  target_link_libraries(ceres_solver_test PRIVATE ikopt_bench)
endif()

# The goal registry (one factory per goal type): the conformance test and the goal benchmark.
target_sources(ikopt_test_support PRIVATE support/goal_registry.cc)
# The custom-goal adapter test includes objectives/autodiff_goal.h, which needs Ceres.
if(TARGET objectives_autodiff_test)
  target_link_libraries(objectives_autodiff_test PRIVATE Ceres::ceres)
endif()

# The module order (tests/check_layering.py): no library file includes a header of a module it
# must not depend on; the second entry shows the check finds every kind of violation.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering.source_tree
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${PROJECT_SOURCE_DIR})
add_test(NAME layering.check_finds_violations
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering_test.py)
set_tests_properties(layering.source_tree layering.check_finds_violations PROPERTIES LABELS unit)

# Collision suites cross-check distances against FCL (a test-only dependency: the library
# computes its distances itself).
find_package(fcl REQUIRED)
foreach(t collision_distance_test collision_model_test collision_goal_test)
  if(TARGET ${t})
    target_link_libraries(${t} PRIVATE fcl)
  endif()
endforeach()
# The table demo checks the original meshes with FCL, read by the collision protocol's judge
# (bench/fcl_collision_check.h; bench/ is always configured with the tests and finds FCL too).
if(TARGET collision_goal_test)
  target_link_libraries(collision_goal_test PRIVATE ikopt_bench_collision)
endif()

# The allocation test counts every heap allocation of its process (bench/allocation_counter.h).
if(TARGET allocation_test)
  target_sources(allocation_test PRIVATE ${PROJECT_SOURCE_DIR}/bench/allocation_counter.cc)
endif()
