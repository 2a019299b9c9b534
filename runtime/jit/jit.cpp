// The JIT driver: optimisation pipeline, ORC LLJIT instances (one per
// optimisation level), the compile cache and the code lifetime.
#include <llvm/Analysis/TargetLibraryInfo.h>
#include <llvm/ExecutionEngine/JITEventListener.h>
#include <llvm/ExecutionEngine/Orc/ExecutionUtils.h>
#include <llvm/ExecutionEngine/Orc/LLJIT.h>
#include <llvm/ExecutionEngine/Orc/RTDyldObjectLinkingLayer.h>
#include <llvm/IR/LegacyPassManager.h>
#include <llvm/IR/Module.h>
#include <llvm/Passes/PassBuilder.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/Support/raw_ostream.h>
#include <llvm/Target/TargetMachine.h>

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "runtime/jit/codegen.h"
#include "runtime/jit/compiled_reward.h"
#include "runtime/jit/object_compiler.h"
#include "runtime/jit/program_memory.h"
#include "runtime/jit/vector_library.h"

namespace rv {

namespace jit {


// One program's code. The step entry is compiled with the block; the batch
// entry (a vectorised loop that costs several times more to compile) on the
// first batched call, from a copy of the program kept until then.
struct CodeBlock {
  llvm::orc::ResourceTrackerSP tracker;
  std::string prefix;
  CompileOptions options;
  CompiledReward::StepFn step = nullptr;
  std::once_flag batch_once;
  CompiledReward::BatchFn batch = nullptr;
  std::optional<checked::Program> program;  // until the batch entry exists

  CompiledReward::BatchFn batch_function();
  ~CodeBlock();
};

namespace {

[[noreturn]] void fail(const std::string& what, llvm::Error err) {
  throw std::runtime_error("revolvec JIT: " + what + ": " + llvm::toString(std::move(err)));
}

template <class T>
T check(llvm::Expected<T> value, const std::string& what) {
  if (!value) fail(what, value.takeError());
  return std::move(*value);
}

llvm::orc::JITTargetMachineBuilder machine_for(OptLevel level) {
  return host_machine(level == OptLevel::O0 ? llvm::CodeGenOpt::None : llvm::CodeGenOpt::Default);
}

// With REVOLVEC_JIT_PERF=1 in the environment, LLVM's perf listener: every
// program's code is written to a jit-PID.dump file (under $JITDUMPDIR or
// $HOME, in .debug/jit/) that `perf inject --jit` reads, so that `perf
// report` names the reward functions instead of showing unknown addresses
// (docs/runtime.md). Read once, when the first JIT is made.
llvm::JITEventListener* perf_listener() {
  static llvm::JITEventListener* const listener = [] {
    const char* flag = std::getenv("REVOLVEC_JIT_PERF");
    bool on = flag != nullptr && std::string(flag) == "1";
    return on ? llvm::JITEventListener::createPerfJITEventListener() : nullptr;
  }();
  return listener;
}

// One JIT per optimisation level, created on first use; all compiles are
// serialised by `mutex` (they take milliseconds), calls into code are not.
class Engine {
 public:
  // Never destroyed: handles in static storage may outlive any static.
  static Engine& get() {
    static Engine* engine = new Engine;
    return *engine;
  }

  std::mutex mutex;
  std::unordered_map<std::string, std::weak_ptr<CodeBlock>> cache;
  std::atomic<std::size_t> compiles{0}, hits{0}, live{0};

  llvm::orc::LLJIT& jit(OptLevel level) {
    std::unique_ptr<llvm::orc::LLJIT>& slot = jits_[level == OptLevel::O0 ? 0 : 1];
    if (!slot) slot = make_jit(level);
    return *slot;
  }

  llvm::TargetMachine& machine(OptLevel level) {
    std::unique_ptr<llvm::TargetMachine>& slot = machines_[level == OptLevel::O0 ? 0 : 1];
    if (!slot) slot = check(machine_for(level).createTargetMachine(), "creating a target machine");
    return *slot;
  }

  std::string next_prefix() { return "rv" + std::to_string(counter_++); }

 private:
  Engine() {
    llvm::InitializeNativeTarget();
    llvm::InitializeNativeTargetAsmPrinter();
    llvm::InitializeNativeTargetAsmParser();
  }

  static std::unique_ptr<llvm::orc::LLJIT> make_jit(OptLevel level) {
    llvm::orc::LLJITBuilder builder;
    builder.setJITTargetMachineBuilder(machine_for(level));
    builder.setCompileFunctionCreator(make_object_compiler);
    builder.setObjectLinkingLayerCreator([](llvm::orc::ExecutionSession& session, const llvm::Triple&) {
      auto memory = [] { return std::make_unique<ProgramMemory>(); };
      auto layer = std::make_unique<llvm::orc::RTDyldObjectLinkingLayer>(session, std::move(memory));
      if (llvm::JITEventListener* perf = perf_listener()) layer->registerJITEventListener(*perf);
      return layer;
    });
    std::unique_ptr<llvm::orc::LLJIT> j = check(builder.create(), "creating the JIT");
    char prefix = j->getDataLayout().getGlobalPrefix();
    llvm::orc::JITDylib& lib = j->getMainJITDylib();
    lib.addGenerator(check(llvm::orc::DynamicLibrarySearchGenerator::GetForCurrentProcess(prefix),
                           "searching the process for libm"));
    // glibc's vector math library, for exp/log/sin/cos in vectorised loops.
    if (auto mvec = llvm::orc::DynamicLibrarySearchGenerator::Load("libmvec.so.1", prefix)) {
      lib.addGenerator(std::move(*mvec));
    } else {
      llvm::consumeError(mvec.takeError());  // scalar calls still work
    }
    return j;
  }

  std::unique_ptr<llvm::orc::LLJIT> jits_[2];
  std::unique_ptr<llvm::TargetMachine> machines_[2];
  std::size_t counter_ = 0;
};

// The library functions the optimiser may assume: glibc's, with libmvec's
// vector variants when `vector_math` (LLVM's table plus vector_library.h's);
// `pow` is withheld so that calls are
// never rewritten (pow(2, x) to exp2(x) can differ in the last bit from the
// interpreter).
llvm::TargetLibraryInfoImpl library_info(const llvm::Triple& triple, bool vector_math) {
  llvm::TargetLibraryInfoImpl tlii(triple);
  if (vector_math) {
    tlii.addVectorizableFunctionsFromVecLib(llvm::TargetLibraryInfoImpl::LIBMVEC_X86, triple);
    tlii.addVectorizableFunctions(vector_library().extra);
  }
  tlii.setUnavailable(llvm::LibFunc_pow);
  return tlii;
}

// The step entry's O2 pipelines. The step module is one function with no
// calls to inline, so LLVM's whole per-module O2 pipeline (inliner,
// interprocedural passes, several rounds of everything) spends most of its
// time finding nothing. Most step functions are straight-line code with a
// few branches (codegen.h writes short vector operations out), and get:
//   sroa                 locals and vector buffers out of stack slots
//   early-cse            slots read twice, subexpressions written twice
//   instcombine, simplifycfg
//   gvn, sccp            redundancy and constants across the branches
//   instcombine, adce, simplifycfg
// A step function with loops (a vector operation longer than that) gets
// loop passes in the middle:
//   loop(...)            loops rotated, fully unrolled where short, deleted
//                        where unused
//   sroa                 stack buffers of vectors, once those loops are gone
//   loop-vectorize       element-wise work over long vectors in SIMD
//                        registers (the same IEEE operations; reductions
//                        stay in order, so the bits do not change)
//   loop-unroll          partial unrolling of what is left
//   sroa, early-cse      buffers written by vector loops and read back at
//                        constant indices
// bench_pipeline compares these with the whole pipeline on generated and
// on the paper's programs: as fast per call or faster, in 14-18% less
// compile time (docs/performance.md).
constexpr const char* kStepPipeline =
    "function(sroa,early-cse,instcombine,simplifycfg,gvn,sccp,instcombine,adce,simplifycfg)";
constexpr const char* kStepLoopPipeline =
    "function(sroa,early-cse,instcombine,simplifycfg,"
    "loop(loop-rotate,indvars,loop-deletion,loop-unroll-full),"
    "sroa,gvn,sccp,instcombine,loop-vectorize,instcombine,simplifycfg,loop-unroll<O2>,"
    "sroa,early-cse,instcombine,adce,simplifycfg)";

// O0 runs no passes at all (and its IR is built for FastISel, codegen.h).
// At O2 the step module gets one of the step pipelines; the batch module
// LLVM's per-module O2 pipeline with the vectorisers, which its loop over
// environments is for.
void optimise(llvm::Module& m, llvm::TargetMachine& tm, const CompileOptions& o, Entry entry,
              bool has_loops) {
  if (o.opt == OptLevel::O0) return;
  bool vectorise = entry == Entry::Batch;
  llvm::PipelineTuningOptions pto;
  pto.LoopVectorization = vectorise;
  pto.SLPVectorization = vectorise;
  llvm::PassBuilder pb(&tm, pto);
  llvm::LoopAnalysisManager lam;
  llvm::FunctionAnalysisManager fam;
  llvm::CGSCCAnalysisManager cgam;
  llvm::ModuleAnalysisManager mam;
  llvm::TargetLibraryInfoImpl tlii =
      library_info(tm.getTargetTriple(), entry == Entry::Batch && o.vector_math);
  fam.registerPass([&] { return llvm::TargetLibraryAnalysis(tlii); });
  pb.registerModuleAnalyses(mam);
  pb.registerCGSCCAnalyses(cgam);
  pb.registerFunctionAnalyses(fam);
  pb.registerLoopAnalyses(lam);
  pb.crossRegisterProxies(lam, fam, cgam, mam);
  llvm::ModulePassManager mpm;
  if (entry == Entry::Step && !o.whole_pipeline) {
    const char* text = has_loops ? kStepLoopPipeline : kStepPipeline;
    if (llvm::Error err = pb.parsePassPipeline(mpm, text)) fail("the step pipeline", std::move(err));
  } else {
    mpm = pb.buildPerModuleDefaultPipeline(llvm::OptimizationLevel::O2);
  }
  mpm.run(m, mam);
}

// Whether the batch entry writes exp out (batch_exp.h): only where its loop
// is vectorised with vector math. The cache key holds this, not the raw flag.
bool writes_out_exp(const CompileOptions& o) {
  return o.opt == OptLevel::O2 && o.vector_math && o.inline_exp;
}

// Builds and optimises one module of a program.
std::unique_ptr<llvm::Module> lower(const checked::Program& p, llvm::LLVMContext& ctx,
                                    const std::string& prefix, Entry entry,
                                    const CompileOptions& o) {
  Engine& e = Engine::get();
  llvm::TargetMachine& tm = e.machine(o.opt);
  LoweredModule lowered =
      build_module(p, ctx, prefix, entry, o.opt == OptLevel::O0, entry == Entry::Batch && writes_out_exp(o));
  std::unique_ptr<llvm::Module> m = std::move(lowered.module);
  m->setDataLayout(tm.createDataLayout());
  m->setTargetTriple(tm.getTargetTriple().str());
  if (entry == Entry::Batch && o.vector_math && vector_library().wide) {
    for (llvm::Function& f : *m) {
      if (!f.isDeclaration()) f.addFnAttr("prefer-vector-width", "512");  // 8 environments per step
    }
  }
  optimise(*m, tm, o, entry, lowered.has_loops);
  return m;
}

std::string cache_key(const checked::Program& p, const CompileOptions& o) {
  return std::string(o.opt == OptLevel::O0 ? "O0" : "O2") + (o.vector_math ? " mvec" : "") +
         (writes_out_exp(o) ? " iexp" : "") +
         (o.whole_pipeline ? " whole\n" : "\n") + checked::dump(p);
}

// Compiles one entry of a program into the block's resource tracker.
llvm::orc::ExecutorAddr add_entry(CodeBlock& block, const checked::Program& p, Entry entry) {
  llvm::orc::LLJIT& j = Engine::get().jit(block.options.opt);
  llvm::orc::ThreadSafeContext ctx(std::make_unique<llvm::LLVMContext>());
  std::unique_ptr<llvm::Module> m = lower(p, *ctx.getContext(), block.prefix, entry, block.options);
  if (llvm::Error err = j.addIRModule(block.tracker, llvm::orc::ThreadSafeModule(std::move(m), ctx))) {
    fail("adding a module", std::move(err));
  }
  std::string name = block.prefix + (entry == Entry::Step ? "_step" : "_batch");
  return check(j.lookup(name), "looking up " + name);
}

std::shared_ptr<CodeBlock> compile_block(const checked::Program& p, const CompileOptions& o) {
  Engine& e = Engine::get();
  auto block = std::make_shared<CodeBlock>();
  block->prefix = e.next_prefix();
  block->options = o;
  block->tracker = e.jit(o.opt).getMainJITDylib().createResourceTracker();
  block->step = add_entry(*block, p, Entry::Step).toPtr<CompiledReward::StepFn>();
  block->program = checked::clone(p);
  ++e.compiles;
  ++e.live;
  return block;
}

}  // namespace

CompiledReward::BatchFn CodeBlock::batch_function() {
  std::call_once(batch_once, [this] {
    std::lock_guard<std::mutex> lock(Engine::get().mutex);
    batch = add_entry(*this, *program, Entry::Batch).toPtr<CompiledReward::BatchFn>();
    program.reset();
  });
  return batch;
}

CodeBlock::~CodeBlock() {
  if (tracker) llvm::consumeError(tracker->remove());
  --Engine::get().live;
}

}  // namespace jit

// ------------------------------------------------------------------ handle

CompiledReward::CompiledReward(std::shared_ptr<jit::CodeBlock> code, std::vector<std::string> names,
                               uint32_t slots, bool success_output)
    : code_(std::move(code)), output_names_(std::move(names)), slot_count_(slots),
      success_output_(success_output), step_(code_->step) {}

void CompiledReward::evaluate_batch(const double* in, double* out, int64_t n, int64_t stride) const {
  code_->batch_function()(in, out, n, stride);
}

CompiledReward::CompiledReward(CompiledReward&&) noexcept = default;
CompiledReward& CompiledReward::operator=(CompiledReward&&) noexcept = default;

// The last handle of a program frees its code (ORC's removal is thread-safe;
// the cache's weak reference then expires).
CompiledReward::~CompiledReward() = default;

CompiledReward compile_reward(const checked::Program& program, const CompileOptions& options) {
  jit::Engine& e = jit::Engine::get();
  std::vector<std::string> names{"total"};
  for (const checked::Component& c : program.components) names.push_back(c.name);
  bool success = checked::has_success_output(program);
  std::string key = jit::cache_key(program, options);
  std::lock_guard<std::mutex> lock(e.mutex);
  if (auto it = e.cache.find(key); it != e.cache.end()) {
    if (std::shared_ptr<jit::CodeBlock> hit = it->second.lock()) {
      ++e.hits;
      return CompiledReward(std::move(hit), std::move(names), program.slot_count, success);
    }
  }
  std::shared_ptr<jit::CodeBlock> block = jit::compile_block(program, options);
  e.cache[key] = block;
  for (auto it = e.cache.begin(); it != e.cache.end();) {  // drop entries of freed code
    it = it->second.expired() ? e.cache.erase(it) : std::next(it);
  }
  return CompiledReward(std::move(block), std::move(names), program.slot_count, success);
}

std::string emit_llvm_ir(const checked::Program& program, const CompileOptions& options) {
  std::lock_guard<std::mutex> lock(jit::Engine::get().mutex);
  std::string text;
  llvm::raw_string_ostream os(text);
  for (jit::Entry entry : {jit::Entry::Step, jit::Entry::Batch}) {
    llvm::LLVMContext ctx;
    jit::lower(program, ctx, "reward", entry, options)->print(os, nullptr);
  }
  return os.str();
}

std::string emit_assembly(const checked::Program& program, const CompileOptions& options) {
  std::lock_guard<std::mutex> lock(jit::Engine::get().mutex);
  std::string out;
  for (jit::Entry entry : {jit::Entry::Step, jit::Entry::Batch}) {
    llvm::LLVMContext ctx;
    std::unique_ptr<llvm::Module> m = jit::lower(program, ctx, "reward", entry, options);
    llvm::SmallString<4096> buffer;
    llvm::raw_svector_ostream os(buffer);
    llvm::legacy::PassManager pm;
    if (jit::Engine::get().machine(options.opt).addPassesToEmitFile(pm, os, nullptr,
                                                                     llvm::CGFT_AssemblyFile)) {
      throw std::runtime_error("revolvec JIT: the target cannot emit assembly");
    }
    pm.run(*m);
    out += std::string(buffer.str());
  }
  return out;
}

JitStats jit_stats() {
  jit::Engine& e = jit::Engine::get();
  return {e.compiles.load(), e.hits.load(), e.live.load()};
}

}  // namespace rv
