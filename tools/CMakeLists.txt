# The `ikopt` command-line program. Each subcommand is one file tools/<name>_command.cc,
# globbed here; declare it in tools/commands.h and add its Add<Name>Command line to main.cc.
find_package(CLI11 REQUIRED)

file(GLOB IKOPT_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc)

# The target is ikopt_cli (the library already owns the name "ikopt"); the binary is `ikopt`.
add_executable(ikopt_cli main.cc cli_support.cc ${IKOPT_COMMAND_SOURCES})
set_target_properties(ikopt_cli PROPERTIES OUTPUT_NAME ikopt)
target_link_libraries(ikopt_cli PRIVATE ikopt::ikopt CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(ikopt_cli PRIVATE ${IKOPT_WARNINGS})
# A command needing more (e.g. the bench harness) adds its library here:
#   target_link_libraries(ikopt_cli PRIVATE <library>)
target_link_libraries(ikopt_cli PRIVATE ikopt_bench)  # `ikopt bench` (bench/harness.h)

install(TARGETS ikopt_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
