# The ANTLR-generated lexer and parser, compiled once as their own static
# library without the project's warnings. Generated with Debian's antlr4 tool
# through a plain custom command (its CMake helper runs a jar that fails).
find_program(ANTLR4_TOOL antlr4 REQUIRED)

set(grammar_file "${CMAKE_CURRENT_SOURCE_DIR}/Reward.g4")
set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/generated")
set(gen_sources
  "${gen_dir}/RewardLexer.cpp"
  "${gen_dir}/RewardParser.cpp"
  "${gen_dir}/RewardVisitor.cpp"
  "${gen_dir}/RewardBaseVisitor.cpp")
set(gen_headers
  "${gen_dir}/RewardLexer.h"
  "${gen_dir}/RewardParser.h"
  "${gen_dir}/RewardVisitor.h"
  "${gen_dir}/RewardBaseVisitor.h")

add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${gen_dir}"
  COMMAND ${ANTLR4_TOOL} -Dlanguage=Cpp -visitor -no-listener -package rvgen -Werror
          -o "${gen_dir}" -Xexact-output-dir "${grammar_file}"
  DEPENDS "${grammar_file}"
  COMMENT "Generating the reward-language parser with ANTLR"
  VERBATIM)

add_library(rv_grammar STATIC ${gen_sources})
target_include_directories(rv_grammar SYSTEM PUBLIC "${gen_dir}" "${ANTLR4_INCLUDE_DIR}")
target_link_libraries(rv_grammar PUBLIC antlr4_shared)
# ANTLR 4.7.2 writes u8"..." literals, which are char8_t (not char) in C++20.
target_compile_options(rv_grammar PRIVATE -w -fno-char8_t)
set_target_properties(rv_grammar PROPERTIES POSITION_INDEPENDENT_CODE ON)
