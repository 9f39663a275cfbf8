# ---- the solve-rate harness (TRAC-IK protocol, KDL side by side) --------------------------
# Always built when the program or the tests are: `ikopt bench` and tests/bench_harness_test
# link it. KDL lives here only, never in the library.
find_package(orocos_kdl REQUIRED)
add_library(ikopt_bench STATIC harness.cc kdl_solvers.cc scaling.cc)
target_include_directories(ikopt_bench PUBLIC ${PROJECT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(ikopt_bench PUBLIC ikopt::ikopt nlohmann_json::nlohmann_json
  PRIVATE ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model console_bridge::console_bridge)
target_compile_options(ikopt_bench PRIVATE ${IKOPT_WARNINGS})

# ---- the collision protocol (`ikopt bench --collision`, bench/collision_protocol.h) ------------
# Judged by FCL on the original meshes: FCL is a dependency of this library and of the program
# only, never of the core library. Without FCL (libfcl-dev) `--collision` says so in one line.
find_package(fcl QUIET)
if(fcl_FOUND)
  add_library(ikopt_bench_collision STATIC collision_protocol.cc fcl_collision_check.cc)
  target_link_libraries(ikopt_bench_collision PUBLIC ikopt_bench PRIVATE fcl assimp::assimp)
  target_compile_options(ikopt_bench_collision PRIVATE ${IKOPT_WARNINGS})
endif()

# ---- the load test of `ikopt serve` (bench/serve_load.cc; CTest serve.load) -----------------
# Built with the program when cpp-httplib was found (tools/CMakeLists.txt).
if(IKOPT_HAVE_HTTPLIB)
  find_package(Threads REQUIRED)
  add_executable(serve_load serve_load.cc)
  target_include_directories(serve_load SYSTEM PRIVATE ${IKOPT_HTTPLIB_INCLUDE_DIR})
  target_link_libraries(serve_load PRIVATE ${IKOPT_HTTPLIB_LIBRARY} Threads::Threads
    nlohmann_json::nlohmann_json)
  target_compile_options(serve_load PRIVATE ${IKOPT_WARNINGS})
endif()

# ---- benchmarks (Google Benchmark and the scaling study) ----------------------------------
if(NOT IKOPT_BUILD_BENCH)
  return()
endif()

if(NOT benchmark_FOUND)
  find_package(benchmark REQUIRED)
endif()

# The Panda and Atlas URDFs come from the shared models folder (IKOPT_MODELS_DIR, top-level
# CMakeLists.txt); a benchmark whose model is absent says so and exits.

# Kinematics: FK and FK + frame Jacobians (Panda, Atlas, a 100-DOF chain).
add_executable(kinematics_benchmark kinematics_benchmark.cc)
target_link_libraries(kinematics_benchmark PRIVATE ikopt::ikopt benchmark::benchmark)
target_compile_definitions(kinematics_benchmark PRIVATE IKOPT_MODELS_DIR="${IKOPT_MODELS_DIR}")
target_compile_options(kinematics_benchmark PRIVATE ${IKOPT_WARNINGS})

# The scaling study (bench/scaling.h): chains of 2..256 DOF, Atlas with 1..5 goals, Buss & Kim's
# Y trees; writes JSON, Markdown and SVG (scripts/bench puts them into docs/).
find_package(CLI11 REQUIRED)
add_executable(scaling_study scaling_main.cc)
target_link_libraries(scaling_study PRIVATE ikopt_bench CLI11::CLI11)
target_compile_definitions(scaling_study PRIVATE IKOPT_MODELS_DIR="${IKOPT_MODELS_DIR}")
target_compile_options(scaling_study PRIVATE ${IKOPT_WARNINGS})

# One model-size measurement (load, workspace, one solve) of a URDF; scripts/bench-model-size
# runs it on generated chains of 10^2..2·10^5 joints.
add_executable(model_size model_size_main.cc)
target_link_libraries(model_size PRIVATE ikopt::ikopt nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_options(model_size PRIVATE ${IKOPT_WARNINGS})

# Goals: residual and residual + Jacobian of every goal type on Panda, instances from the same
# registry as the conformance test (tests/support/goal_registry.cc, compiled in: it needs only
# ikopt).
add_executable(objectives_benchmark objectives_benchmark.cc
  ${PROJECT_SOURCE_DIR}/tests/support/goal_registry.cc)
target_include_directories(objectives_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(objectives_benchmark PRIVATE ikopt::ikopt benchmark::benchmark)
target_compile_definitions(objectives_benchmark PRIVATE IKOPT_MODELS_DIR="${IKOPT_MODELS_DIR}")
target_compile_options(objectives_benchmark PRIVATE ${IKOPT_WARNINGS})

# Solvers: one Panda pose solve per backend from a near seed, the mid-limit seed and an
# already-solved seed; one local attempt of lm, ceres and (experiment) ceres::TinySolver.
# Ceres is linked for the TinySolver header only (the library keeps Ceres private).
add_executable(solver_benchmark solver_benchmark.cc allocation_counter.cc)
target_link_libraries(solver_benchmark PRIVATE ikopt::ikopt benchmark::benchmark Ceres::ceres)
target_compile_definitions(solver_benchmark PRIVATE IKOPT_MODELS_DIR="${IKOPT_MODELS_DIR}")
target_compile_options(solver_benchmark PRIVATE ${IKOPT_WARNINGS})
# scripts/overhead-time (the #17 overhead factor in CPU time) and solver_benchmark --iterations:
# one short round; what it checks is in the test's docstring.
if(IKOPT_BUILD_TESTS)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME bench.overhead_time
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/overhead_time_test.py
      ${PROJECT_SOURCE_DIR}/scripts/overhead-time ${CMAKE_BINARY_DIR}
      ${IKOPT_MODELS_DIR}/panda/panda.urdf ${CMAKE_CURRENT_BINARY_DIR}/overhead_time_test)
  set_tests_properties(bench.overhead_time PROPERTIES LABELS unit TIMEOUT 300
    SKIP_REGULAR_EXPRESSION "SKIPPED: models not found")
endif()

# Collision: the all-pairs self-distance query with gradients (objectives/collision_goal.h) on
# the Panda's mesh hulls and the iiwa14's primitives.
add_executable(collision_benchmark collision_benchmark.cc)
target_link_libraries(collision_benchmark PRIVATE ikopt::ikopt benchmark::benchmark)
target_compile_definitions(collision_benchmark PRIVATE IKOPT_MODELS_DIR="${IKOPT_MODELS_DIR}")
target_compile_options(collision_benchmark PRIVATE ${IKOPT_WARNINGS})
