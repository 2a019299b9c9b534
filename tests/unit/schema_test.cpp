// Schemas: the shipped ones parse with the sizes of ../shared/specs/envs.md,
// and a user's schema is validated.
#include <doctest/doctest.h>

#include "envs/schemas.h"
#include "tests/unit/test_support.h"

namespace rv::test {
namespace {

TEST_CASE("the shipped schemas parse and have the specified layout") {
  const SchemaLibrary& lib = envs::builtin_schemas();
  CHECK(lib.names() == std::vector<std::string>{"driving", "humanoid", "door", "loop", "pendulum"});

  const Schema& driving = *lib.find("driving");
  CHECK(driving.variables.size() == 16);
  CHECK(driving.slot_count == 19);
  for (const char* name : {"curr_x", "curr_y", "vx", "vy", "yaw", "pitch", "speed", "collision",
                           "min_pos", "angular_velocity_x", "angular_velocity_y",
                           "angular_velocity_z", "action_list", "total_step_counter",
                           "episode_step_counter", "distance"}) {
    CHECK_MESSAGE(driving.find(name), name);
  }
  CHECK(driving.find("action_list")->type == Type::vector(4));
  CHECK(driving.find("collision")->type == Type::bool_());
  CHECK(driving.find("episode_step_counter")->type == Type::int_());

  const Schema& humanoid = *lib.find("humanoid");
  CHECK(humanoid.find("observation")->type == Type::vector(376));
  CHECK(humanoid.find("action")->type == Type::vector(17));
  CHECK(humanoid.find("torso_z")->slot == 0);
  CHECK(humanoid.find("torso_velocity")->slot == 22);
  CHECK(humanoid.find("external_contact_forces")->type == Type::vector(84));

  const Schema& door = *lib.find("door");
  CHECK(door.find("observation")->type == Type::vector(39));
  CHECK(door.find("joint_velocities")->type == Type::vector(30));
  CHECK(door.find("joint_forces")->type == Type::vector(28));
  CHECK(door.find("door_hinge_angle")->slot == 28);
  CHECK(door.find("palm_to_handle")->slot == 35);
  CHECK(door.find("door_hinge_velocity")->slot == 39 + 28);
}

TEST_CASE("slices cover their base vectors without overlap where intended") {
  const Schema& humanoid = *envs::builtin_schemas().find("humanoid");
  uint32_t covered = 1;  // torso_z
  for (const char* name : {"torso_orientation", "joint_positions", "torso_velocity",
                           "torso_angular_velocity", "joint_velocities", "com_inertia",
                           "com_velocity", "actuator_forces", "external_contact_forces"}) {
    const SchemaVariable* v = humanoid.find(name);
    REQUIRE(v);
    CHECK(v->slot == covered);
    covered += v->type.length;
  }
  CHECK(covered == 376);
}

TEST_CASE("a user schema with errors is rejected with positions") {
  Diagnostics diags;
  SourceFile f("s.toml", "[environment]\nname = \"x\"\n[[variable]]\nname = \"v\"\ntype = \"vec3\"\ndescription = \"d\"\n");
  CHECK_FALSE(parse_schema(f, diags));
  REQUIRE(diags.error_count() == 1);
  CHECK(diags.sorted()[0].code == "RV4002");
  CHECK(diags.sorted()[0].span.line == 5);
}

}  // namespace
}  // namespace rv::test
