# The lecture's character-IK cases, built in-tree: a small library (the cases, also linked by
# tests/character_cases_test.cc) and a program that runs them and writes their SVGs.
add_library(ikopt_character_cases STATIC lecture_cases.cc)
target_include_directories(ikopt_character_cases PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ikopt_character_cases PUBLIC ikopt::ikopt)
target_compile_options(ikopt_character_cases PRIVATE ${IKOPT_WARNINGS})

add_executable(character_cases main.cc)
target_link_libraries(character_cases PRIVATE ikopt_character_cases)
target_compile_options(character_cases PRIVATE ${IKOPT_WARNINGS})
