# A program that uses an installed ikopt as its IK backend:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<ikopt install prefix>
#   cmake --build build && ./build/link_as_backend [model.urdf [frame]]
cmake_minimum_required(VERSION 3.16)
project(link_as_backend LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ikopt CONFIG REQUIRED)

add_executable(link_as_backend main.cc)
target_link_libraries(link_as_backend PRIVATE ikopt::ikopt)
