// The aspects judges tick: every task's aspects program checks against its
// schema and scores every aspect it declares, and the meter aggregates a
// program's per-step scores as envs/core/aspects.h says (mean, weighted
// mean, minimum, maximum; clipped; NaN counted as 0.5).
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "compiler/frontend.h"
#include "envs/core/aspects.h"
#include "envs/registry.h"
#include "envs/schemas.h"

namespace rv::envs {
namespace {

TEST_CASE("every task's aspects program checks and scores each aspect it declares") {
  for (const auto& t : builtin_tasks()) {
    CAPTURE(t->name());
    FrontendResult r = check_text("aspects.rv", t->spec().aspects_program, t->schemas());
    REQUIRE(r.ok());
    CHECK((r.checked->env == t->name() || r.checked->env == t->spec().task.variant_of));
    const std::vector<AspectMeasure>& measures = t->spec().aspects;
    REQUIRE(measures.size() == t->info().aspects.size());
    std::vector<std::string> outputs{"total"};
    for (const checked::Component& c : r.checked->components) outputs.push_back(c.name);
    CHECK_NOTHROW(AspectMeter(measures, outputs));
    CHECK(t->programs().aspects->output_names() == outputs);
  }
}

TEST_CASE("the aspect meter: mean, weighted mean, minimum and maximum over episodes") {
  std::vector<AspectMeasure> m{{"a", "a", AspectOver::Mean}, {"b", "b", AspectOver::Mean},
                               {"low", "low", AspectOver::Min}, {"high", "high", AspectOver::Max}};
  std::vector<std::string> outputs{"total", "a", "b", "b_weight", "low", "high"};
  AspectMeter meter(m, outputs);
  // episode 1: a = 0.2, 0.6; b counted only at the second step; low dips to 0; high peaks at 0.9
  meter.step(std::vector<double>{0, 0.2, 0.1, 0, 0.8, 0.3});
  meter.step(std::vector<double>{0, 0.6, 0.7, 1, 0.0, 0.9});
  meter.end_episode();
  // episode 2: beyond [0, 1] is clipped, NaN counts as 0.5
  meter.step(std::vector<double>{0, 3.0, NAN, 1, -2.0, 0.1});
  meter.end_episode();
  meter.end_episode();  // an empty episode counts nothing
  auto s = meter.scores();
  REQUIRE(s.size() == 4);
  CHECK(s[0].first == "a");
  CHECK(s[0].second == doctest::Approx((0.4 + 1.0) / 2));
  CHECK(s[1].second == doctest::Approx((0.7 + 0.5) / 2));
  CHECK(s[2].second == doctest::Approx((0.0 + 0.0) / 2));
  CHECK(s[3].second == doctest::Approx((0.9 + 0.1) / 2));
  AspectMeter nothing(m, outputs);
  CHECK(nothing.scores()[0].second == 0.5);
  CHECK_THROWS_WITH(AspectMeter({{"gone", "missing"}}, outputs), doctest::Contains("no component `missing`"));
}

}  // namespace
}  // namespace rv::envs
