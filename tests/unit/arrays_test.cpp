// Matrices and masks: hand-computed values of every form the checker writes
// out (subscripts, row broadcasting, axis reductions, literals, masks, where,
// argmin/argmax with ties and NaN, with_element, reshape, quat_to_matrix and
// transform), each run by the interpreter and the JIT at O0 and O2, which
// must agree bit for bit (eval_on_driving).
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "tests/unit/runtime_test_support.h"

namespace rv::test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const std::string kM = "reshape([1.0, 2.0, 3.0, 4.0, 5.0, 6.0], 2, 3)";  // [[1, 2, 3], [4, 5, 6]]

double on_m(const std::string& expr_of_m) {
  std::string e = expr_of_m;
  for (std::size_t at = e.find('M'); at != std::string::npos; at = e.find('M', at + kM.size())) e.replace(at, 1, kM);
  return eval_on_driving(e);
}

TEST_CASE("matrices: subscripts, broadcasting and reductions along an axis") {
  CHECK(on_m("M[1, 2]") == 6.0);
  CHECK(on_m("M[-1, -3]") == 4.0);
  CHECK(on_m("sum(M[1])") == 15.0);               // a row
  CHECK(on_m("sum(M[:, 1])") == 7.0);             // a column
  CHECK(on_m("M[0:1][0, 2]") == 3.0);             // rows stay a matrix
  CHECK(on_m("sum(M[:, 0:3:2])") == 14.0);        // columns 0 and 2: 1 + 3 + 4 + 6
  CHECK(on_m("(M - [1.0, 2.0, 3.0])[1, 2]") == 3.0);  // a row subtracted from each row
  CHECK(on_m("([10.0, 20.0, 30.0] / M)[1, 1]") == 4.0);
  CHECK(on_m("sum(M, axis=0)[2]") == 9.0);
  CHECK(on_m("sum(M, axis=1)[1]") == 15.0);
  CHECK(on_m("mean(M, axis=-1)[0]") == 2.0);
  CHECK(on_m("max(M, axis=-2)[0]") == 4.0);
  CHECK(on_m("norm(M, axis=1)[0]") == std::sqrt(14.0));
  CHECK(on_m("norm(M)") == std::sqrt(91.0));      // all elements (Frobenius), as numpy.linalg.norm
  CHECK(on_m("float(len(M))") == 2.0);            // rows, as len of a numpy array
  CHECK(on_m("flatten(M)[4]") == 5.0);
  CHECK(on_m("reshape(M, 3, 2)[2, 0]") == 5.0);
  CHECK(eval_on_driving("[[1.0, 2.0], [3.0, 4.0]][1, 0]") == 3.0);
  CHECK(eval_on_driving("clip([[1.0, 5.0], [-3.0, 4.0]], 0.0, [2.0, 3.0])[0, 1]") == 3.0);
  CHECK(eval_on_driving("sum(where([[1.0, 5.0], [-3.0, 4.0]] > 2.0, 1.0, 0.0))") == 2.0);
  CHECK(eval_on_driving("with_element([1.0, 2.0, 3.0], -1, 9.0)[2]") == 9.0);
  CHECK(eval_on_driving("sum(with_element([1.0, 2.0, 3.0], 0, speed))", 5.0) == 10.0);
}

TEST_CASE("masks: elementwise comparisons, and/or/not, any, all, count, where") {
  CHECK(eval_on_driving("float(count([1.0, 2.0, 3.0] > 1.5))") == 2.0);
  CHECK(eval_on_driving("float(count(0.5 < [1.0, 2.0, 3.0] < 2.5))") == 2.0);  // a chain of masks
  CHECK(eval_on_driving("float(any([1.0, 2.0] > 5.0))") == 0.0);
  CHECK(eval_on_driving("float(all([1.0, 2.0] > 0.0))") == 1.0);
  CHECK(eval_on_driving("float(count(not ([1.0, 2.0, 3.0] > 1.5)))") == 1.0);
  CHECK(eval_on_driving("float(count([1.0, 2.0, 3.0] > 1.5 and [true, false, true]))") == 1.0);
  CHECK(eval_on_driving("float(count([1.0, 2.0, 3.0] > 2.5 or speed > 0.0))", 1.0) == 3.0);  // a bool for every element
  CHECK(eval_on_driving("float(([1.0, 2.0] > 1.5)[1])") == 1.0);
  CHECK(eval_on_driving("float(count(([1.0, 2.0] > 1.5) == [false, false]))") == 1.0);
  CHECK(eval_on_driving("sum(where([1.0, -2.0, 3.0] > 0.0, [1.0, -2.0, 3.0], 0.0))") == 4.0);
  CHECK(eval_on_driving("sum(where(speed > 0.0, [1.0, 2.0], [3.0, 4.0]))", -1.0) == 7.0);
  CHECK(eval_on_driving("sum(float([1.0, 2.0, 3.0] >= 2.0))") == 2.0);
  // NaN compares false, as in numpy: not (NaN > 0) is true.
  CHECK(eval_on_driving("float(count([speed, 1.0] > 0.0))", kNaN) == 1.0);
  CHECK(std::isnan(eval_on_driving("sum(where([true, false], [speed, 1.0], 0.0))", kNaN)));
}

TEST_CASE("argmin and argmax: the first on ties, the first NaN if any (as numpy)") {
  CHECK(eval_on_driving("float(argmin([3.0, 1.0, 1.0, 2.0]))") == 1.0);
  CHECK(eval_on_driving("float(argmax([3.0, 1.0, 3.0, 2.0]))") == 0.0);
  CHECK(eval_on_driving("float(argmin([7.0]))") == 0.0);
  CHECK(eval_on_driving("float(argmin([1.0, speed, 0.0, speed]))", kNaN) == 1.0);
  CHECK(eval_on_driving("float(argmax([speed, 5.0, 9.0]))", kNaN) == 0.0);
  CHECK(eval_on_driving("float(argmin(norm(reshape([0.0, 3.0, 1.0, 1.0, 2.0, 2.0], 3, 2) - [1.0, 1.0], axis=1)))") == 1.0);
}

TEST_CASE("quat_to_matrix agrees with quat_rotate; transform moves points by a pose") {
  const std::string q = "[0.32163376045133846, -0.53605626741889745, 0.75047877438645638, 0.21442250696755899]";
  const std::string v = "[0.4, -1.2, 2.5]";
  for (int i = 0; i < 3; ++i) {
    std::string k = std::to_string(i);
    double by_matrix = eval_on_driving("sum(quat_to_matrix(" + q + ") * " + v + ", axis=1)[" + k + "]");
    double by_rotation = eval_on_driving("quat_rotate(" + q + ", " + v + ")[" + k + "]");
    CHECK(by_matrix == doctest::Approx(by_rotation).epsilon(1e-14));
  }
  CHECK(eval_on_driving("sum(quat_to_matrix([1.0, 0.0, 0.0, 0.0]) * [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], "
                        "[0.0, 0.0, 1.0]])") == 3.0);  // the identity
  const std::string pose = "[1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0]";  // a half turn about z
  CHECK(eval_on_driving("transform(" + pose + ", [1.0, 0.0, 0.0])[0]") == 0.0);
  CHECK(eval_on_driving("transform(" + pose + ", [[1.0, 0.0, 0.0], [0.0, 1.0, 5.0]])[1, 1]") == 1.0);
  CHECK(eval_on_driving("transform(" + pose + ", [[1.0, 0.0, 0.0], [0.0, 1.0, 5.0]])[1, 2]") == 8.0);
}

}  // namespace
}  // namespace rv::test
