# Two ways to write a custom goal for ikopt, checked by the same gradient checker.
# In the ikopt tree it is built with the tests (target custom_objective, CTest
# example.custom_objective). Against an installed ikopt:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<ikopt install prefix>
#   cmake --build build && ./build/custom_objective
cmake_minimum_required(VERSION 3.16)
project(custom_objective LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

if(NOT TARGET ikopt::ikopt)
  find_package(ikopt CONFIG REQUIRED)
endif()
# Only for objectives/autodiff_goal.h (Ceres Jets); the rest of ikopt needs Eigen alone.
find_package(Ceres REQUIRED)

add_executable(custom_objective main.cc)
target_link_libraries(custom_objective PRIVATE ikopt::ikopt Ceres::ceres)

if(TARGET ikopt AND COMMAND add_test)
  add_test(NAME example.custom_objective COMMAND custom_objective)
  set_tests_properties(example.custom_objective PROPERTIES LABELS example TIMEOUT 60)
endif()
