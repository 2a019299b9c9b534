#include "runtime/semantics.h"

namespace rv::sem {

bool exponent_is_two(const checked::Expr& e) {
  using checked::Op;
  if ((e.op == Op::IntToFloat || e.op == Op::Broadcast) && e.args.size() == 1) {
    return exponent_is_two(*e.args[0]);
  }
  if (e.op != Op::Const) return false;
  return e.type.kind == ScalarKind::Int ? e.ivalue == 2 : e.fvalue == 2.0;
}

}  // namespace rv::sem
