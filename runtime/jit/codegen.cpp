#include "runtime/jit/codegen.h"

#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/Intrinsics.h>
#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>
#include <llvm/IR/Verifier.h>
#include <llvm/Support/raw_ostream.h>

#include <stdexcept>
#include <unordered_map>

#include "runtime/jit/batch_exp.h"
#include "runtime/semantics.h"

namespace rv::jit {

namespace {

using checked::Expr;
using checked::Op;
using llvm::Value;

// A local's value: a scalar, a vector in a stack buffer, or a vector that is
// a view of an input or another local (re-read element by element, no copy).
struct LocalValue {
  Value* scalar = nullptr;
  Value* buffer = nullptr;
  const Expr* view = nullptr;
};

bool is_view(const Expr& e) {
  if (e.op == Op::Input || e.op == Op::Local) return true;
  return e.op == Op::Slice && is_view(*e.args[0]);
}

// True when evaluating `e` calls libm or loops over a vector: worth a branch
// rather than computing both arms of a select.
bool expensive(const Expr& e) {
  if (e.op == Op::Call) {
    switch (e.builtin) {
      case BuiltinId::Abs: case BuiltinId::Sign: case BuiltinId::Min: case BuiltinId::Max:
      case BuiltinId::Clip: case BuiltinId::Relu: case BuiltinId::Floor: case BuiltinId::Ceil:
      case BuiltinId::Round: case BuiltinId::ToFloat: case BuiltinId::ToInt: case BuiltinId::Sqrt:
        break;
      default:
        return true;
    }
  }
  if (e.op == Op::Pow && !sem::exponent_is_two(*e.args[1])) return true;
  if (e.op == Op::Mod && e.type.kind == ScalarKind::Float) return true;  // fmod
  for (const checked::ExprPtr& a : e.args) {
    if (expensive(*a)) return true;
  }
  return false;
}

class BodyEmitter {
 public:
  // `branch_selects`: scalar selects with an expensive arm become branches
  // (the step entry; the batch entry keeps selects so that its loop can be
  // vectorised). Either way both arms mean the same: expressions are pure.
  // `fast_isel`: avoid the operations x86 FastISel cannot select (see
  // plain_unary), for O0 (codegen.h). `inline_exp`: exp as batch_exp.h's
  // plain operations instead of a libm call. A function of two arguments is
  // the step entry itself, with stride 1.
  BodyEmitter(llvm::Module& m, llvm::Function* fn, const checked::Program& p, bool branch_selects,
              bool fast_isel, bool inline_exp)
      : m_(m), ctx_(m.getContext()), b_(ctx_), fn_(fn), program_(p), branch_selects_(branch_selects),
        fast_isel_(fast_isel), inline_exp_(inline_exp), f64_(llvm::Type::getDoubleTy(ctx_)),
        i64_(llvm::Type::getInt64Ty(ctx_)), i1_(llvm::Type::getInt1Ty(ctx_)) {
    auto* entry = llvm::BasicBlock::Create(ctx_, "entry", fn_);
    b_.SetInsertPoint(entry);
    in_ = fn_->getArg(0);
    out_ = fn_->getArg(1);
    stride_ = fn_->arg_size() > 2 ? static_cast<Value*>(fn_->getArg(2)) : i64(1);
  }

  // Emits the body; returns whether any vector operation became a loop.
  bool emit() {
    locals_.resize(program_.locals.size());
    std::vector<bool> early = early_locals();
    for (std::size_t k = 0; k < program_.locals.size(); ++k) {
      if (early[k]) define_local(k);
    }
    for (std::size_t k = 0; k < program_.locals.size(); ++k) {
      if (!early[k]) define_local(k);
    }
    store_output(0, scalar(*program_.total));
    for (std::size_t c = 0; c < program_.components.size(); ++c) {
      store_output(1 + c, locals_[program_.components[c].local].scalar);
    }
    b_.CreateRetVoid();
    return has_loops_;
  }

 private:
  llvm::Module& m_;
  llvm::LLVMContext& ctx_;
  llvm::IRBuilder<> b_;
  llvm::Function* fn_;
  const checked::Program& program_;
  bool branch_selects_;
  bool fast_isel_;
  bool inline_exp_;
  llvm::Type* f64_;
  llvm::Type* i64_;
  llvm::Type* i1_;
  Value* in_ = nullptr;
  Value* out_ = nullptr;
  Value* stride_ = nullptr;
  std::vector<LocalValue> locals_;
  std::unordered_map<const Expr*, Value*> prepared_;  // scalars hoisted out of vector loops
  bool has_loops_ = false;

  // ---------------------------------------------------------------- plumbing

  Value* f64(double x) { return llvm::ConstantFP::get(f64_, x); }
  Value* i64(int64_t x) { return llvm::ConstantInt::get(i64_, static_cast<uint64_t>(x), true); }

  Value* entry_alloca(llvm::Type* type, const char* name) {
    llvm::IRBuilder<> at(&fn_->getEntryBlock(), fn_->getEntryBlock().begin());
    return at.CreateAlloca(type, nullptr, name);
  }

  // Address of environment slot `slot + offset`.
  Value* slot_address(uint32_t slot, Value* offset) {
    Value* index = b_.CreateMul(b_.CreateAdd(i64(slot), offset), stride_);
    return b_.CreateGEP(f64_, in_, index);
  }

  void store_output(std::size_t k, Value* v) {
    Value* index = b_.CreateMul(i64(static_cast<int64_t>(k)), stride_);
    b_.CreateStore(v, b_.CreateGEP(f64_, out_, index));
  }

  llvm::FunctionCallee libm(const char* name, unsigned arity) {
    std::vector<llvm::Type*> params(arity, f64_);
    llvm::FunctionCallee f = m_.getOrInsertFunction(name, llvm::FunctionType::get(f64_, params, false));
    if (auto* fn = llvm::dyn_cast<llvm::Function>(f.getCallee())) {
      fn->setDoesNotAccessMemory();  // errno is never read
      fn->setDoesNotThrow();
      fn->setWillReturn();
    }
    return f;
  }
  Value* exp(Value* x) { return inline_exp_ ? emit_batch_exp(b_, x) : call1("exp", x); }
  Value* call1(const char* name, Value* x) { return b_.CreateCall(libm(name, 1), {x}); }
  Value* call2(const char* name, Value* x, Value* y) { return b_.CreateCall(libm(name, 2), {x, y}); }
  Value* intrinsic1(llvm::Intrinsic::ID id, Value* x) {
    return fast_isel_ ? plain_unary(id, x) : b_.CreateUnaryIntrinsic(id, x);
  }

  // x86 FastISel (LLVM 16) selects sqrt but not fabs, floor, ceil,
  // roundeven, copysign, frem or fptosi.sat; one of those sends its whole
  // block to SelectionDAG, several times slower to compile. The same values
  // by other means: fabs clears the sign bit, the rounding functions are
  // glibc's (exact, like the intrinsics).
  Value* plain_unary(llvm::Intrinsic::ID id, Value* x) {
    switch (id) {
      case llvm::Intrinsic::fabs: return from_bits(b_.CreateAnd(bits(x), i64(INT64_MAX)));
      case llvm::Intrinsic::floor: return call1("floor", x);
      case llvm::Intrinsic::ceil: return call1("ceil", x);
      case llvm::Intrinsic::roundeven: return call1("roundeven", x);
      default: return b_.CreateUnaryIntrinsic(id, x);
    }
  }
  Value* bits(Value* x) { return b_.CreateBitCast(x, i64_); }
  Value* from_bits(Value* x) { return b_.CreateBitCast(x, f64_); }

  Value* copysign(Value* magnitude, Value* sign) {
    if (!fast_isel_) return b_.CreateBinaryIntrinsic(llvm::Intrinsic::copysign, magnitude, sign);
    Value* s = b_.CreateAnd(bits(sign), i64(INT64_MIN));
    return from_bits(b_.CreateOr(b_.CreateAnd(bits(magnitude), i64(INT64_MAX)), s));
  }

  // acc = init; for (i = from; i < to; ++i) acc = step(acc, i); returns acc.
  // Ranges of at most kUnrollLimit iterations (quaternions, positions, the
  // last few actions) are written out with constant indices, so the step
  // code of most programs has no loop at all: nothing for O2's loop passes
  // to do (jit.cpp skips them) and fewer blocks for O0's code generator.
  // Longer ranges become a loop with the accumulator in a phi. `init` may be
  // null when there is nothing to carry (`step` then returns null).
  static constexpr int64_t kUnrollLimit = 8;

  template <class Step>
  Value* reduce(int64_t from, int64_t to, Value* init, Step step) {
    if (to - from <= kUnrollLimit) {
      Value* acc = init;
      for (int64_t k = from; k < to; ++k) acc = step(acc, i64(k));
      return acc;
    }
    has_loops_ = true;
    llvm::BasicBlock* pre = b_.GetInsertBlock();
    auto* header = llvm::BasicBlock::Create(ctx_, "loop", fn_);
    auto* inner = llvm::BasicBlock::Create(ctx_, "loop.body", fn_);
    auto* exit = llvm::BasicBlock::Create(ctx_, "loop.exit", fn_);
    b_.CreateBr(header);
    b_.SetInsertPoint(header);
    llvm::PHINode* i = b_.CreatePHI(i64_, 2, "i");
    i->addIncoming(i64(from), pre);
    llvm::PHINode* acc = init ? b_.CreatePHI(init->getType(), 2, "acc") : nullptr;
    if (acc) acc->addIncoming(init, pre);
    b_.CreateCondBr(b_.CreateICmpSLT(i, i64(to)), inner, exit);
    b_.SetInsertPoint(inner);
    Value* next = step(static_cast<Value*>(acc), static_cast<Value*>(i));
    llvm::BasicBlock* latch = b_.GetInsertBlock();
    i->addIncoming(b_.CreateAdd(i, i64(1)), latch);
    if (acc) acc->addIncoming(next, latch);
    b_.CreateBr(header);
    b_.SetInsertPoint(exit);
    return acc;
  }

  // for (i = from; i < to; ++i) body(i), by the same rule.
  template <class Body>
  void for_range(int64_t from, int64_t to, Body body) {
    reduce(from, to, nullptr, [&](Value*, Value* i) -> Value* {
      body(i);
      return nullptr;
    });
  }

  // ---------------------------------------------------------------- locals
  // The locals to define first: views, and scalars that reduce a vector
  // (sum, std, norm, ...) and read no local but earlier ones of this kind.
  // A reduction is a long chain of dependent arithmetic; defined ahead of
  // the rest, it runs while the processor waits on the libm calls that
  // follow, instead of holding up the call that needs it (box 13's step:
  // 21 ns instead of 24). The order is free: expressions are pure and
  // total, so every order computes the same values.
  std::vector<bool> early_locals() const {
    std::vector<bool> early(program_.locals.size(), false);
    for (std::size_t k = 0; k < early.size(); ++k) {
      const Expr& v = *program_.locals[k].value;
      early[k] = (v.type.is_vector() ? is_view(v) : reduces(v)) && reads_only(v, early);
    }
    return early;
  }
  static bool reduces(const Expr& e) {
    if (e.op == Op::Call && !e.type.is_vector() && !e.args.empty() && e.args[0]->type.is_vector()) {
      return true;
    }
    for (const checked::ExprPtr& a : e.args) {
      if (reduces(*a)) return true;
    }
    return false;
  }
  static bool reads_only(const Expr& e, const std::vector<bool>& defined) {
    if (e.op == Op::Local && !defined[e.local]) return false;
    for (const checked::ExprPtr& a : e.args) {
      if (!reads_only(*a, defined)) return false;
    }
    return true;
  }

  void define_local(std::size_t k) {
    const Expr& value = *program_.locals[k].value;
    if (!value.type.is_vector()) {
      locals_[k].scalar = scalar(value);
    } else if (is_view(value)) {
      locals_[k].view = &value;
    } else {
      locals_[k].buffer = materialize(value);
    }
  }

  Value* materialize(const Expr& e) {
    prepare(e);
    Value* buffer = entry_alloca(llvm::ArrayType::get(f64_, e.type.length), "vec");
    for_range(0, e.type.length, [&](Value* i) {
      b_.CreateStore(element(e, i), b_.CreateGEP(f64_, buffer, i));
    });
    return buffer;
  }

  // Evaluates, ahead of a loop over `e`, the scalars its elements read.
  void prepare(const Expr& e) {
    if (prepared_.count(&e)) return;
    switch (e.op) {
      case Op::Broadcast: prepared_[&e] = scalar(*e.args[0]); return;
      case Op::MakeVector: {
        Value* buffer = entry_alloca(llvm::ArrayType::get(f64_, e.type.length), "lit");
        for (std::size_t k = 0; k < e.args.size(); ++k) {
          b_.CreateStore(scalar(*e.args[k]), b_.CreateGEP(f64_, buffer, i64(static_cast<int64_t>(k))));
        }
        prepared_[&e] = buffer;
        return;
      }
      case Op::Select:
        prepared_[e.args[0].get()] = scalar(*e.args[0]);
        prepare(*e.args[1]);
        prepare(*e.args[2]);
        return;
      case Op::Local: {
        const LocalValue& l = locals_[e.local];
        if (l.view) prepare(*l.view);
        return;
      }
      default:
        for (const checked::ExprPtr& a : e.args) {
          if (a->type.is_vector()) prepare(*a);
        }
    }
  }

  // ---------------------------------------------------------------- vectors

  // Element `i` of vector expression `e` (prepare(e) has run).
  Value* element(const Expr& e, Value* i) {
    switch (e.op) {
      case Op::Input: return b_.CreateLoad(f64_, slot_address(e.slot, i));
      case Op::Local: {
        const LocalValue& l = locals_[e.local];
        if (l.view) return element(*l.view, i);
        return b_.CreateLoad(f64_, b_.CreateGEP(f64_, l.buffer, i));
      }
      case Op::Slice: return element(*e.args[0], b_.CreateAdd(i, i64(e.start)));
      case Op::Broadcast: return prepared_.at(&e);
      case Op::MakeVector: return b_.CreateLoad(f64_, b_.CreateGEP(f64_, prepared_.at(&e), i));
      case Op::Neg: return b_.CreateFNeg(element(*e.args[0], i));
      case Op::Select:
        return b_.CreateSelect(prepared_.at(e.args[0].get()), element(*e.args[1], i),
                               element(*e.args[2], i));
      case Op::Call: {
        std::vector<Value*> args;
        for (const checked::ExprPtr& a : e.args) args.push_back(element(*a, i));
        return float_builtin(e.builtin, args);
      }
      default: {
        Value* a = element(*e.args[0], i);
        if (e.op == Op::Pow && sem::exponent_is_two(*e.args[1])) return b_.CreateFMul(a, a);
        return float_binary(e.op, a, element(*e.args[1], i));
      }
    }
  }

  // Left-to-right reduction from element 0 (sem::sum, sem::prod, ...).
  template <class Combine>
  Value* fold(const Expr& v, Combine combine) {
    return reduce(1, v.type.length, element(v, i64(0)),
                  [&](Value* acc, Value* i) { return combine(acc, element(v, i)); });
  }

  Value* reduction(const Expr& call) {
    const Expr* v = call.args[0].get();
    prepare(*v);
    Value* n = f64(static_cast<double>(v->type.length));
    auto add = [&](Value* a, Value* x) { return b_.CreateFAdd(a, x); };
    switch (call.builtin) {
      case BuiltinId::Sum: return fold(*v, add);
      case BuiltinId::Prod: return fold(*v, [&](Value* a, Value* x) { return b_.CreateFMul(a, x); });
      case BuiltinId::Mean: return b_.CreateFDiv(fold(*v, add), n);
      case BuiltinId::MinOf: return fold(*v, [&](Value* a, Value* x) { return fmin(a, x); });
      case BuiltinId::MaxOf: return fold(*v, [&](Value* a, Value* x) { return fmax(a, x); });
      case BuiltinId::Norm: return intrinsic1(llvm::Intrinsic::sqrt, dot(*v, *v));
      case BuiltinId::Dot: prepare(*call.args[1]); return dot(*v, *call.args[1]);
      case BuiltinId::Var: return variance(*v);
      case BuiltinId::Std: return intrinsic1(llvm::Intrinsic::sqrt, variance(*v));
      default: throw std::logic_error("reduction");
    }
  }

  // sem::dot: a0*b0 + a1*b1 + ... left to right.
  Value* dot(const Expr& a, const Expr& c) {
    Value* first = b_.CreateFMul(element(a, i64(0)), element(c, i64(0)));
    return reduce(1, a.type.length, first, [&](Value* acc, Value* i) {
      return b_.CreateFAdd(acc, b_.CreateFMul(element(a, i), element(c, i)));
    });
  }

  // sem::var: two passes over the vector, which is materialised first unless
  // it is a view (so its elements are computed once, as in the interpreter).
  Value* variance(const Expr& v) {
    Expr holder;
    const Expr* src = &v;
    LocalValue tmp;
    if (!is_view(v)) {
      tmp.buffer = materialize(v);
      locals_.push_back(tmp);
      holder.op = Op::Local;
      holder.type = v.type;
      holder.local = static_cast<uint32_t>(locals_.size() - 1);
      src = &holder;
    }
    Value* n = f64(static_cast<double>(v.type.length));
    Value* m = b_.CreateFDiv(fold(*src, [&](Value* a, Value* x) { return b_.CreateFAdd(a, x); }), n);
    Value* d0 = b_.CreateFSub(element(*src, i64(0)), m);
    Value* squares = reduce(1, v.type.length, b_.CreateFMul(d0, d0), [&](Value* acc, Value* i) {
      Value* d = b_.CreateFSub(element(*src, i), m);
      return b_.CreateFAdd(acc, b_.CreateFMul(d, d));
    });
    return b_.CreateFDiv(squares, n);
  }

  // ---------------------------------------------------------------- scalars

  Value* scalar(const Expr& e) {
    switch (e.op) {
      case Op::Const:
        if (e.type.kind == ScalarKind::Bool) return llvm::ConstantInt::get(i1_, e.bvalue ? 1 : 0);
        if (e.type.kind == ScalarKind::Int) return i64(e.ivalue);
        return f64(e.fvalue);
      case Op::Input: return input(e);
      case Op::Local: return locals_[e.local].scalar;
      case Op::Neg:
        if (e.type.kind == ScalarKind::Int) return b_.CreateSub(i64(0), scalar(*e.args[0]));
        return b_.CreateFNeg(scalar(*e.args[0]));
      case Op::Not: return b_.CreateNot(scalar(*e.args[0]));
      case Op::And: return b_.CreateAnd(scalar(*e.args[0]), scalar(*e.args[1]));
      case Op::Or: return b_.CreateOr(scalar(*e.args[0]), scalar(*e.args[1]));
      case Op::Lt: case Op::Le: case Op::Gt: case Op::Ge: case Op::Eq: case Op::Ne:
        return compare(e);
      case Op::Select: {
        if (branch_selects_ && (expensive(*e.args[1]) || expensive(*e.args[2]))) return branch(e);
        Value* c = scalar(*e.args[0]);
        Value* a = scalar(*e.args[1]);
        Value* d = scalar(*e.args[2]);
        return b_.CreateSelect(c, a, d);
      }
      case Op::Call: return call(e);
      case Op::Index: {
        prepare(*e.args[0]);
        return element(*e.args[0], i64(e.start));
      }
      case Op::IntToFloat: return b_.CreateSIToFP(scalar(*e.args[0]), f64_);
      default: return arithmetic(e);
    }
  }

  // A select as control flow: only the arm that is taken is computed.
  Value* branch(const Expr& e) {
    Value* c = scalar(*e.args[0]);
    auto* then_bb = llvm::BasicBlock::Create(ctx_, "then", fn_);
    auto* else_bb = llvm::BasicBlock::Create(ctx_, "else", fn_);
    auto* join = llvm::BasicBlock::Create(ctx_, "join", fn_);
    b_.CreateCondBr(c, then_bb, else_bb);
    b_.SetInsertPoint(then_bb);
    Value* a = scalar(*e.args[1]);
    llvm::BasicBlock* a_end = b_.GetInsertBlock();
    b_.CreateBr(join);
    b_.SetInsertPoint(else_bb);
    Value* d = scalar(*e.args[2]);
    llvm::BasicBlock* d_end = b_.GetInsertBlock();
    b_.CreateBr(join);
    b_.SetInsertPoint(join);
    llvm::PHINode* phi = b_.CreatePHI(a->getType(), 2);
    phi->addIncoming(a, a_end);
    phi->addIncoming(d, d_end);
    return phi;
  }

  // Bool slots are true when nonzero (NaN included); int slots saturate.
  Value* input(const Expr& e) {
    Value* x = b_.CreateLoad(f64_, slot_address(e.slot, i64(0)));
    if (e.type.kind == ScalarKind::Bool) return b_.CreateFCmpUNE(x, f64(0.0));
    if (e.type.kind == ScalarKind::Int) return to_int(x);
    return x;
  }

  Value* to_int(Value* x) {  // sem::to_int
    if (!fast_isel_) return b_.CreateIntrinsic(llvm::Intrinsic::fptosi_sat, {i64_, f64_}, {x});
    // The plain conversion is poison out of range, where a select discards it.
    Value* big = b_.CreateFCmpOGE(x, f64(9223372036854775808.0));
    Value* small = b_.CreateFCmpOLT(x, f64(-9223372036854775808.0));
    Value* r = b_.CreateSelect(big, i64(INT64_MAX), b_.CreateFPToSI(x, i64_));
    r = b_.CreateSelect(small, i64(INT64_MIN), r);
    return b_.CreateSelect(is_nan(x), i64(0), r);
  }

  Value* arithmetic(const Expr& e) {
    Value* a = scalar(*e.args[0]);
    if (e.type.kind != ScalarKind::Int) {
      if (e.op == Op::Pow && sem::exponent_is_two(*e.args[1])) return b_.CreateFMul(a, a);
      return float_binary(e.op, a, scalar(*e.args[1]));
    }
    Value* c = scalar(*e.args[1]);
    switch (e.op) {
      case Op::Add: return b_.CreateAdd(a, c);  // wraps: no nsw/nuw flags
      case Op::Sub: return b_.CreateSub(a, c);
      case Op::Mul: return b_.CreateMul(a, c);
      case Op::FloorDiv: return int_floor_div(a, c, false);
      default: return int_floor_div(a, c, true);
    }
  }

  Value* float_binary(Op op, Value* a, Value* c) {
    switch (op) {
      case Op::Add: return b_.CreateFAdd(a, c);
      case Op::Sub: return b_.CreateFSub(a, c);
      case Op::Mul: return b_.CreateFMul(a, c);
      case Op::Div: return b_.CreateFDiv(a, c);
      case Op::FloorDiv: return intrinsic1(llvm::Intrinsic::floor, b_.CreateFDiv(a, c));
      case Op::Mod: return float_mod(a, c);
      case Op::Pow: return call2("pow", a, c);
      default: throw std::logic_error("float_binary");
    }
  }

  Value* float_mod(Value* a, Value* c) {  // sem::mod (double)
    Value* r = fast_isel_ ? call2("fmod", a, c) : b_.CreateFRem(a, c);
    Value* flip = b_.CreateXor(b_.CreateFCmpOLT(r, f64(0.0)), b_.CreateFCmpOLT(c, f64(0.0)));
    Value* adjusted = b_.CreateSelect(flip, b_.CreateFAdd(r, c), r);
    Value* zero = copysign(f64(0.0), c);
    return b_.CreateSelect(b_.CreateFCmpUNE(r, f64(0.0)), adjusted, zero);
  }

  // sem::floor_div / sem::mod (int64): the divisor is replaced by 1 where
  // the hardware division would trap, and the result fixed up after.
  Value* int_floor_div(Value* a, Value* c, bool want_mod) {
    Value* zero = b_.CreateICmpEQ(c, i64(0));
    Value* overflow = b_.CreateAnd(b_.CreateICmpEQ(a, i64(std::numeric_limits<int64_t>::min())),
                                   b_.CreateICmpEQ(c, i64(-1)));
    Value* safe = b_.CreateSelect(b_.CreateOr(zero, overflow), i64(1), c);
    Value* q = b_.CreateSDiv(a, safe);
    Value* r = b_.CreateSRem(a, safe);
    Value* adjust = b_.CreateAnd(b_.CreateICmpNE(r, i64(0)),
                                 b_.CreateICmpSLT(b_.CreateXor(r, c), i64(0)));
    Value* result = want_mod ? b_.CreateSelect(adjust, b_.CreateAdd(r, c), r)
                             : b_.CreateSelect(adjust, b_.CreateSub(q, i64(1)), q);
    Value* special = want_mod ? i64(0) : b_.CreateSelect(zero, i64(0), a);
    return b_.CreateSelect(b_.CreateOr(zero, overflow), special, result);
  }

  Value* compare(const Expr& e) {
    Value* a = scalar(*e.args[0]);
    Value* c = scalar(*e.args[1]);
    ScalarKind k = e.args[0]->type.kind;
    if (k == ScalarKind::Bool) return e.op == Op::Eq ? b_.CreateICmpEQ(a, c) : b_.CreateICmpNE(a, c);
    if (k == ScalarKind::Int) {
      switch (e.op) {
        case Op::Lt: return b_.CreateICmpSLT(a, c);
        case Op::Le: return b_.CreateICmpSLE(a, c);
        case Op::Gt: return b_.CreateICmpSGT(a, c);
        case Op::Ge: return b_.CreateICmpSGE(a, c);
        case Op::Eq: return b_.CreateICmpEQ(a, c);
        default: return b_.CreateICmpNE(a, c);
      }
    }
    switch (e.op) {
      case Op::Lt: return b_.CreateFCmpOLT(a, c);
      case Op::Le: return b_.CreateFCmpOLE(a, c);
      case Op::Gt: return b_.CreateFCmpOGT(a, c);
      case Op::Ge: return b_.CreateFCmpOGE(a, c);
      case Op::Eq: return b_.CreateFCmpOEQ(a, c);
      default: return b_.CreateFCmpUNE(a, c);  // NaN != NaN is true
    }
  }

  Value* is_nan(Value* x) { return b_.CreateFCmpUNO(x, x); }
  Value* fmin(Value* a, Value* c) {  // sem::min (double)
    return b_.CreateSelect(b_.CreateOr(b_.CreateFCmpOLE(a, c), is_nan(a)), a, c);
  }
  Value* fmax(Value* a, Value* c) {  // sem::max (double)
    return b_.CreateSelect(b_.CreateOr(b_.CreateFCmpOGE(a, c), is_nan(a)), a, c);
  }

  Value* call(const Expr& e) {
    switch (e.builtin) {
      case BuiltinId::Sum: case BuiltinId::Mean: case BuiltinId::Prod: case BuiltinId::Std:
      case BuiltinId::Var: case BuiltinId::Norm: case BuiltinId::MinOf: case BuiltinId::MaxOf:
      case BuiltinId::Dot:
        return reduction(e);
      case BuiltinId::ToFloat: return b_.CreateSelect(scalar(*e.args[0]), f64(1.0), f64(0.0));
      case BuiltinId::ToInt: {
        Value* x = scalar(*e.args[0]);
        return e.args[0]->type.kind == ScalarKind::Bool ? b_.CreateZExt(x, i64_) : to_int(x);
      }
      default: break;
    }
    std::vector<Value*> args;
    for (const checked::ExprPtr& a : e.args) args.push_back(scalar(*a));
    if (e.type.kind == ScalarKind::Int) return int_builtin(e.builtin, args);
    return float_builtin(e.builtin, args);
  }

  Value* int_builtin(BuiltinId id, const std::vector<Value*>& x) {
    auto imin = [&](Value* a, Value* c) { return b_.CreateSelect(b_.CreateICmpSLE(a, c), a, c); };
    auto imax = [&](Value* a, Value* c) { return b_.CreateSelect(b_.CreateICmpSGE(a, c), a, c); };
    switch (id) {
      case BuiltinId::Abs:
        return b_.CreateSelect(b_.CreateICmpSLT(x[0], i64(0)), b_.CreateSub(i64(0), x[0]), x[0]);
      case BuiltinId::Sign:
        return b_.CreateSelect(b_.CreateICmpSGT(x[0], i64(0)), i64(1),
                               b_.CreateSelect(b_.CreateICmpSLT(x[0], i64(0)), i64(-1), i64(0)));
      case BuiltinId::Min: return imin(x[0], x[1]);
      case BuiltinId::Max: return imax(x[0], x[1]);
      default: return imin(imax(x[0], x[1]), x[2]);  // clip
    }
  }

  Value* float_builtin(BuiltinId id, const std::vector<Value*>& x) {
    switch (id) {
      case BuiltinId::Exp: return exp(x[0]);
      case BuiltinId::Expm1: return call1("expm1", x[0]);
      case BuiltinId::Log: return call1("log", x[0]);
      case BuiltinId::Log1p: return call1("log1p", x[0]);
      case BuiltinId::Log2: return call1("log2", x[0]);
      case BuiltinId::Log10: return call1("log10", x[0]);
      case BuiltinId::Sqrt: return intrinsic1(llvm::Intrinsic::sqrt, x[0]);
      case BuiltinId::Abs: return intrinsic1(llvm::Intrinsic::fabs, x[0]);
      case BuiltinId::Sign:  // sem::sign
        return b_.CreateSelect(b_.CreateFCmpOGT(x[0], f64(0.0)), f64(1.0),
                               b_.CreateSelect(b_.CreateFCmpOLT(x[0], f64(0.0)), f64(-1.0), x[0]));
      case BuiltinId::Tanh: return call1("tanh", x[0]);
      case BuiltinId::Sigmoid:  // sem::sigmoid
        return b_.CreateFDiv(f64(1.0), b_.CreateFAdd(f64(1.0), exp(b_.CreateFNeg(x[0]))));
      case BuiltinId::Softplus: {  // sem::softplus
        Value* tail = call1("log1p", exp(b_.CreateFNeg(intrinsic1(llvm::Intrinsic::fabs, x[0]))));
        return b_.CreateFAdd(fmax(x[0], f64(0.0)), tail);
      }
      case BuiltinId::Relu: return fmax(x[0], f64(0.0));
      case BuiltinId::Sin: return call1("sin", x[0]);
      case BuiltinId::Cos: return call1("cos", x[0]);
      case BuiltinId::Tan: return call1("tan", x[0]);
      case BuiltinId::Asin: return call1("asin", x[0]);
      case BuiltinId::Acos: return call1("acos", x[0]);
      case BuiltinId::Atan: return call1("atan", x[0]);
      case BuiltinId::Sinh: return call1("sinh", x[0]);
      case BuiltinId::Cosh: return call1("cosh", x[0]);
      case BuiltinId::Floor: return intrinsic1(llvm::Intrinsic::floor, x[0]);
      case BuiltinId::Ceil: return intrinsic1(llvm::Intrinsic::ceil, x[0]);
      case BuiltinId::Round: return intrinsic1(llvm::Intrinsic::roundeven, x[0]);
      case BuiltinId::Pow: return call2("pow", x[0], x[1]);
      case BuiltinId::Atan2: return call2("atan2", x[0], x[1]);
      case BuiltinId::Hypot: return call2("hypot", x[0], x[1]);
      case BuiltinId::Min: return fmin(x[0], x[1]);
      case BuiltinId::Max: return fmax(x[0], x[1]);
      case BuiltinId::Clip: return fmin(fmax(x[0], x[1]), x[2]);
      default: throw std::logic_error("float_builtin");
    }
  }
};

llvm::Function* declare(llvm::Module& m, const std::string& name, std::vector<llvm::Type*> params,
                        bool internal) {
  auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(m.getContext()), params, false);
  auto linkage = internal ? llvm::Function::InternalLinkage : llvm::Function::ExternalLinkage;
  llvm::Function* fn = llvm::Function::Create(type, linkage, name, m);
  fn->setDoesNotThrow();
  fn->addParamAttr(0, llvm::Attribute::NoAlias);
  fn->addParamAttr(1, llvm::Attribute::NoAlias);
  return fn;
}

void emit_batch(llvm::Module& m, llvm::Function* body, const std::string& prefix) {
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* ptr = llvm::PointerType::getUnqual(ctx);
  llvm::Type* i64 = llvm::Type::getInt64Ty(ctx);
  llvm::Type* f64 = llvm::Type::getDoubleTy(ctx);
  llvm::Function* fn = declare(m, prefix + "_batch", {ptr, ptr, i64, i64}, false);
  auto* entry = llvm::BasicBlock::Create(ctx, "entry", fn);
  auto* loop = llvm::BasicBlock::Create(ctx, "env", fn);
  auto* done = llvm::BasicBlock::Create(ctx, "done", fn);
  llvm::IRBuilder<> b(entry);
  llvm::Value* n = fn->getArg(2);
  b.CreateCondBr(b.CreateICmpSGT(n, llvm::ConstantInt::get(i64, 0)), loop, done);
  b.SetInsertPoint(loop);
  llvm::PHINode* i = b.CreatePHI(i64, 2, "env");
  i->addIncoming(llvm::ConstantInt::get(i64, 0), entry);
  b.CreateCall(body, {b.CreateGEP(f64, fn->getArg(0), i), b.CreateGEP(f64, fn->getArg(1), i), fn->getArg(3)});
  llvm::Value* next = b.CreateAdd(i, llvm::ConstantInt::get(i64, 1));
  i->addIncoming(next, loop);
  b.CreateCondBr(b.CreateICmpSLT(next, n), loop, done);
  b.SetInsertPoint(done);
  b.CreateRetVoid();
}

}  // namespace

LoweredModule build_module(const checked::Program& program, llvm::LLVMContext& context,
                           const std::string& prefix, Entry entry, bool fast_isel, bool inline_exp) {
  auto m = std::make_unique<llvm::Module>(prefix, context);
  bool has_loops = false;
  llvm::Type* ptr = llvm::PointerType::getUnqual(context);
  if (entry == Entry::Step) {
    llvm::Function* step = declare(*m, prefix + "_step", {ptr, ptr}, false);
    has_loops = BodyEmitter(*m, step, program, true, fast_isel, false).emit();
  } else {
    llvm::Function* body =
        declare(*m, prefix + "_body", {ptr, ptr, llvm::Type::getInt64Ty(context)}, true);
    body->addFnAttr(llvm::Attribute::AlwaysInline);
    BodyEmitter(*m, body, program, false, fast_isel, inline_exp).emit();
    emit_batch(*m, body, prefix);
    has_loops = true;
  }
  std::string errors;
  llvm::raw_string_ostream os(errors);
  if (llvm::verifyModule(*m, &os)) throw std::logic_error("invalid IR for " + prefix + ": " + os.str());
  return {std::move(m), has_loops};
}

}  // namespace rv::jit
