// The reused codegen pipeline (object_compiler.h).
#include "runtime/jit/object_compiler.h"

#include <llvm/ADT/SmallVector.h>
#include <llvm/ExecutionEngine/Orc/CompileUtils.h>
#include <llvm/IR/LegacyPassManager.h>
#include <llvm/IR/Module.h>
#include <llvm/MC/MCContext.h>
#include <llvm/Support/SmallVectorMemoryBuffer.h>
#include <llvm/Support/raw_ostream.h>
#include <llvm/Target/TargetMachine.h>

#include <mutex>
#include <stdexcept>
#include <string>

namespace rv::jit {

namespace {

class ObjectCompiler final : public llvm::orc::IRCompileLayer::IRCompiler {
 public:
  explicit ObjectCompiler(std::unique_ptr<llvm::TargetMachine> machine)
      : IRCompiler(llvm::orc::irManglingOptionsFromTargetOptions(machine->Options)),
        machine_(std::move(machine)),
        stream_(object_) {}

  // False when the target cannot emit objects (then nothing is usable).
  bool build() {
    llvm::MCContext* context = nullptr;
    return !machine_->addPassesToEmitMC(passes_, context, stream_);
  }

  llvm::Expected<std::unique_ptr<llvm::MemoryBuffer>> operator()(llvm::Module& m) override {
    std::lock_guard<std::mutex> lock(mutex_);
    object_.clear();  // the stream appends to the vector; its position is the vector's size
    passes_.run(m);
    return std::make_unique<llvm::SmallVectorMemoryBuffer>(
        std::move(object_), "<object compiled from " + m.getModuleIdentifier() + ">",
        /*RequiresNullTerminator=*/false);
  }

 private:
  std::mutex mutex_;
  std::unique_ptr<llvm::TargetMachine> machine_;
  llvm::SmallVector<char, 0> object_;
  llvm::raw_svector_ostream stream_;  // writes into object_
  llvm::legacy::PassManager passes_;
};

}  // namespace

llvm::orc::JITTargetMachineBuilder host_machine(llvm::CodeGenOpt::Level level) {
  llvm::Expected<llvm::orc::JITTargetMachineBuilder> jtmb =
      llvm::orc::JITTargetMachineBuilder::detectHost();
  if (!jtmb) {
    throw std::runtime_error("revolvec JIT: detecting the host CPU: " +
                             llvm::toString(jtmb.takeError()));
  }
  jtmb->setCodeGenOptLevel(level);
  jtmb->getOptions().AllowFPOpFusion = llvm::FPOpFusion::Strict;  // never contract into FMA
  // LLVM's JIT default on x86-64 is the large code model.
  jtmb->setCodeModel(llvm::CodeModel::Small);
  jtmb->setRelocationModel(llvm::Reloc::PIC_);
  return std::move(*jtmb);
}

llvm::Expected<std::unique_ptr<llvm::orc::IRCompileLayer::IRCompiler>> make_object_compiler(
    llvm::orc::JITTargetMachineBuilder machine) {
  llvm::Expected<std::unique_ptr<llvm::TargetMachine>> tm = machine.createTargetMachine();
  if (!tm) return tm.takeError();
  auto compiler = std::make_unique<ObjectCompiler>(std::move(*tm));
  if (!compiler->build()) {
    return llvm::make_error<llvm::StringError>("the target cannot emit object code",
                                               llvm::inconvertibleErrorCode());
  }
  return compiler;
}

}  // namespace rv::jit
