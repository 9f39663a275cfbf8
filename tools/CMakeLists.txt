# The `ikopt` command-line program. Each subcommand is one file tools/<name>_command.cc,
# globbed here; declare it in tools/commands.h and add its Add<Name>Command line to main.cc.
find_package(CLI11 REQUIRED)

file(GLOB IKOPT_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc)

# The target is ikopt_cli (the library already owns the name "ikopt"); the binary is `ikopt`.
# `ikopt view` / `ikopt serve` (docs/viewer.md): the viewer bundle built by scripts/build-viewer
# (viewer/dist/viewer.js) is embedded at configure time; without it the build still succeeds and
# both commands report that the viewer is not built in.
include(${PROJECT_SOURCE_DIR}/cmake/embed_viewer.cmake)
ikopt_embed_viewer(${PROJECT_SOURCE_DIR}/viewer/dist/viewer.js
                   ${CMAKE_CURRENT_BINARY_DIR}/generated/view_bundle.cc)
set(IKOPT_VIEWER_BUNDLE_FOUND OFF)
if(EXISTS ${PROJECT_SOURCE_DIR}/viewer/dist/viewer.js)
  set(IKOPT_VIEWER_BUNDLE_FOUND ON)
endif()
set(IKOPT_VIEWER_BUNDLE_FOUND ${IKOPT_VIEWER_BUNDLE_FOUND} PARENT_SCOPE)

add_executable(ikopt_cli main.cc cli_support.cc view_scene.cc view_geometry.cc
  ${CMAKE_CURRENT_BINARY_DIR}/generated/view_bundle.cc ${IKOPT_COMMAND_SOURCES})
set_target_properties(ikopt_cli PROPERTIES OUTPUT_NAME ikopt)
target_link_libraries(ikopt_cli PRIVATE ikopt::ikopt CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(ikopt_cli PRIVATE ${IKOPT_WARNINGS})
# A command needing more (e.g. the bench harness) adds its library here:
#   target_link_libraries(ikopt_cli PRIVATE <library>)
target_link_libraries(ikopt_cli PRIVATE ikopt_bench)  # `ikopt bench` (bench/harness.h)
# `ikopt bench --collision` (bench/collision_protocol.h): FCL judges the answers; optional.
find_package(fcl QUIET)
if(fcl_FOUND)
  target_link_libraries(ikopt_cli PRIVATE ikopt_bench_collision)
  target_compile_definitions(ikopt_cli PRIVATE IKOPT_HAVE_FCL=1)
else()
  message(STATUS "ikopt bench --collision: FCL not found (libfcl-dev): the protocol is disabled")
endif()
# `ikopt view`: the links' visual / collision geometry (urdfdom) and mesh triangles (assimp).
target_link_libraries(ikopt_cli PRIVATE urdfdom::urdfdom_model console_bridge::console_bridge
  assimp::assimp)

# `ikopt serve`: cpp-httplib (Debian libcpp-httplib-dev: a header and a shared library). Without
# it the command exists and reports that it was built without the HTTP server.
find_path(IKOPT_HTTPLIB_INCLUDE_DIR httplib.h)
find_library(IKOPT_HTTPLIB_LIBRARY NAMES cpp-httplib)
find_package(Threads REQUIRED)
if(IKOPT_HTTPLIB_INCLUDE_DIR AND IKOPT_HTTPLIB_LIBRARY)
  message(STATUS "ikopt serve: cpp-httplib ${IKOPT_HTTPLIB_LIBRARY}")
  target_include_directories(ikopt_cli SYSTEM PRIVATE ${IKOPT_HTTPLIB_INCLUDE_DIR})
  target_link_libraries(ikopt_cli PRIVATE ${IKOPT_HTTPLIB_LIBRARY} Threads::Threads)
  target_compile_definitions(ikopt_cli PRIVATE IKOPT_HAVE_HTTPLIB=1)
  set(IKOPT_HAVE_HTTPLIB ON PARENT_SCOPE)
else()
  message(STATUS "ikopt serve: cpp-httplib not found (libcpp-httplib-dev): serve disabled")
  set(IKOPT_HAVE_HTTPLIB OFF PARENT_SCOPE)
endif()

install(TARGETS ikopt_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
