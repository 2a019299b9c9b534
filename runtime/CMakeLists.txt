# What runs a checked reward program: the reference interpreter, the LLVM
# ORC JIT (all LLVM code is in jit/batch_exp.cpp, jit/codegen.cpp, jit/jit.cpp,
# jit/mapping_pool.cpp, jit/object_compiler.cpp, jit/program_memory.cpp and
# jit/vector_library.cpp), the non-finite policy and the component
# statistics.
find_package(LLVM 16 REQUIRED CONFIG)

add_library(rv_runtime STATIC
  semantics.cpp
  interp/interpreter.cpp
  nonfinite.cpp
  stats/component_stats.cpp
  reward_evaluator.cpp
  jit/batch_exp.cpp
  jit/codegen.cpp
  jit/jit.cpp
  jit/object_compiler.cpp
  jit/mapping_pool.cpp
  jit/program_memory.cpp
  jit/vector_library.cpp)
target_link_libraries(rv_runtime PUBLIC rv_compiler PRIVATE LLVM nlohmann_json::nlohmann_json)
# LLVM's headers as system headers; not `llvm-config --cxxflags` (it adds -fno-exceptions).
target_include_directories(rv_runtime SYSTEM PRIVATE ${LLVM_INCLUDE_DIRS})
separate_arguments(llvm_definitions UNIX_COMMAND "${LLVM_DEFINITIONS}")
target_compile_options(rv_runtime PRIVATE ${llvm_definitions})
# The interpreter is the semantic reference: no contraction into FMA.
target_compile_options(rv_runtime PRIVATE -ffp-contract=off)
revolvec_warnings(rv_runtime)
# Also linked into the Python extension module.
set_target_properties(rv_runtime PROPERTIES POSITION_INDEPENDENT_CODE ON)
