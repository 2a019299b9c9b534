# The reward-language front end: source -> syntax tree -> checked program,
# plus diagnostics, schemas, the built-in table, lints and program diffs.
# Only compiler/parse/ sees ANTLR; only schema.cpp sees toml++.
add_library(rv_compiler STATIC
  support/text.cpp
  support/config_table.cpp
  source/source_file.cpp
  diagnostics/diagnostic.cpp
  diagnostics/codes.cpp
  diagnostics/render.cpp
  types/type.cpp
  syntax/ast.cpp
  syntax/printer.cpp
  syntax/program_key.cpp
  parse/parse.cpp
  parse/build_ast.cpp
  schema/schema.cpp
  builtins/builtins.cpp
  builtins/library_names.cpp
  checked/checked.cpp
  check/check_program.cpp
  check/check_expr.cpp
  check/check_call.cpp
  check/check_geometry.cpp
  check/check_shape.cpp
  check/check_array.cpp
  lint/lint.cpp
  diff/program_diff.cpp
  generate/random_program.cpp
  export/python_flavour.cpp
  export/python_names.cpp
  export/python_helpers.cpp
  export/python_expr.cpp
  export/python_export.cpp
  frontend.cpp)
target_include_directories(rv_compiler PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rv_compiler
  PUBLIC fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE rv_grammar tomlplusplus::tomlplusplus)
revolvec_warnings(rv_compiler)
set_target_properties(rv_compiler PROPERTIES POSITION_INDEPENDENT_CODE ON)
