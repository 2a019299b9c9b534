#include "runtime/jit/vector_library.h"

#include <dlfcn.h>
#include <llvm/ADT/StringMap.h>
#include <llvm/TargetParser/Host.h>

#include <deque>
#include <string>

namespace rv::jit {

namespace {

struct Candidate {
  const char* scalar;  // libm name (or LLVM intrinsic name)
  const char* stem;    // libmvec name after the vector-ABI prefix
  int arity;
  bool in_llvm_table;  // LLVM already maps the 4-wide variant
};

constexpr Candidate kCandidates[] = {
    {"exp", "exp", 1, true},       {"llvm.exp.f64", "exp", 1, true}, {"log", "log", 1, true},
    {"llvm.log.f64", "log", 1, true}, {"sin", "sin", 1, true},       {"llvm.sin.f64", "sin", 1, true},
    {"cos", "cos", 1, true},       {"llvm.cos.f64", "cos", 1, true}, {"tanh", "tanh", 1, false},
    {"atan", "atan", 1, false},    {"atan2", "atan2", 2, false},     {"expm1", "expm1", 1, false},
    {"log1p", "log1p", 1, false},  {"log2", "log2", 1, false},       {"log10", "log10", 1, false},
};

bool host_has_avx512() {
  llvm::StringMap<bool> features;
  return llvm::sys::getHostCPUFeatures(features) && features.lookup("avx512f");
}

VectorLibrary probe() {
  VectorLibrary lib;
  void* mvec = dlopen("libmvec.so.1", RTLD_LAZY | RTLD_LOCAL);
  if (!mvec) return lib;
  static std::deque<std::string> names;  // VecDesc holds StringRefs
  lib.wide = host_has_avx512();
  for (const Candidate& c : kCandidates) {
    std::string args(static_cast<std::size_t>(c.arity), 'v');
    for (int width : {4, 8}) {
      if ((width == 4 && c.in_llvm_table) || (width == 8 && !lib.wide)) continue;
      std::string name = std::string(width == 4 ? "_ZGVdN4" : "_ZGVeN8") + args + "_" + c.stem;
      if (!dlsym(mvec, name.c_str())) continue;
      names.push_back(name);
      lib.extra.push_back({c.scalar, names.back(), llvm::ElementCount::getFixed(width)});
    }
  }
  return lib;  // libmvec stays loaded: the JIT resolves these names in it
}

}  // namespace

const VectorLibrary& vector_library() {
  static const VectorLibrary lib = probe();
  return lib;
}

}  // namespace rv::jit
