#include "envs/registry.h"

#include <fmt/format.h>

#include <stdexcept>
#include <vector>

#include "compiler/support/embedded_file.h"
#include "envs/door/door_env.h"
#include "envs/driving/driving_env.h"
#include "envs/humanoid/humanoid_env.h"
#include "envs/pendulum/pendulum_env.h"
#include "envs/schemas.h"

namespace rv::envs {

std::span<const EmbeddedFile> embedded_experts();  // generated from envs/*/expert.rv
std::span<const EmbeddedFile> embedded_aspects();  // generated from envs/*/aspects.rv

namespace {

std::string_view embedded_text(std::span<const EmbeddedFile> files, std::string_view name, const char* what) {
  for (const EmbeddedFile& f : files) {
    if (f.name == name) return f.text;
  }
  throw std::logic_error(fmt::format("no {} embedded for `{}`", what, name));
}

struct Text {
  std::vector<AspectMeasure> aspects;
  std::string fitness, actions, observation;
};

EnvEntry entry(std::string_view name, std::unique_ptr<Env> (*make)(), Text text, int max_steps,
               bool small) {
  const Schema* schema = builtin_schemas().find(name);
  if (!schema) throw std::logic_error(fmt::format("no schema for environment `{}`", name));
  EnvEntry e{name, make, {}, embedded_text(embedded_experts(), name, "expert reward"), small, std::move(text.aspects),
             embedded_text(embedded_aspects(), name, "aspects program")};
  std::vector<std::string> labels;
  for (const AspectMeasure& a : e.aspect_measures) labels.push_back(a.label);
  e.task = {std::string(name), schema->title, schema->description, std::move(labels),
            std::move(text.fitness), std::move(text.actions), std::move(text.observation), max_steps};
  return e;
}

constexpr AspectOver kMean = AspectOver::Mean, kMin = AspectOver::Min, kMax = AspectOver::Max;

// The street grid's aspects; the loop (no other cars, no intersections)
// has no collision aspect and calls the turns corners.
std::vector<AspectMeasure> driving_aspects(bool street_grid) {
  std::vector<AspectMeasure> a;
  if (street_grid) a.push_back({"collision avoidance", "collision_avoidance", kMin});
  a.push_back({"lane keeping", "lane_keeping", kMean});
  a.push_back({"managing consistent speed", "consistent_speed", kMean});
  a.push_back({"smooth steering", "smooth_steering", kMean});
  a.push_back({street_grid ? "intersection and turn handling" : "corner handling", "turn_handling", kMean});
  return a;
}

const char* kDrivingActions =
    "index i in [0, 66): throttle i / 33 (integer division: off or on), steering command "
    "-0.8 + 0.05 (i % 33), steering angle command x 40 degrees (-32 to +32 in 2 degree steps)";
const char* kDrivingObservation =
    "28 values: heading (sin, cos), vx / 10, vy / 10, speed / 10, steering / 0.8, signed "
    "lateral offset / 4, heading error / pi, centreline points 5, 10 and 20 m ahead in the car "
    "frame (x / 20, y / 20), 9 rays (-80 to +80 degrees, 20 apart, range / 20; the middle one is "
    "the front distance), action_list / 0.8, last throttle";

std::unique_ptr<Env> make_driving() {
  return std::make_unique<driving::DrivingEnv>(driving::street_grid_config());
}
std::unique_ptr<Env> make_loop() {
  return std::make_unique<driving::DrivingEnv>(driving::single_loop_config());
}

std::unique_ptr<Env> make_humanoid() { return std::make_unique<HumanoidEnv>(); }
std::unique_ptr<Env> make_door() { return std::make_unique<DoorEnv>(); }
std::unique_ptr<Env> make_pendulum() { return std::make_unique<PendulumEnv>(); }

std::vector<EnvEntry> build_registry() {
  std::vector<EnvEntry> r;
  const std::string eq2 =
      "Eq. 2: the mean over the episode's steps of -1 on a collision, 0 below 2.5 or above "
      "15 m/s or farther than 4 m from the nearest waypoint, else the mean of a speed score (1 in "
      "[8, 11.5] m/s) and a distance score (1 within 0.5 m of a waypoint, 0 beyond 1 m)";
  r.push_back(entry("driving", make_driving,
                    {driving_aspects(true), eq2, kDrivingActions, kDrivingObservation},
                    1000, false));
  r.push_back(entry("humanoid", make_humanoid,
                    {{{"stays upright", "stays_upright", kMin}, {"forward speed", "forward_speed", kMean},
                      {"human-like gait", "human_like_gait", kMean}, {"natural arm movement", "natural_arms", kMean},
                      {"keeps a straight course", "straight_course", kMean}},
                     "Eq. 3: the mean forward velocity of the centre of mass over the episode if "
                     "the humanoid stayed upright for all 1000 steps, else 0",
                     "17 motor commands in [-0.4, 0.4] (abdomen y, z, x; right hip x, z, y, knee; "
                     "left hip x, z, y, knee; right shoulder 1, 2, elbow; left shoulder 1, 2, elbow), "
                     "times gears 100 (300 hip y, 200 knee, 25 arms); frame skip 5 at 0.003 s",
                     "376 values: qpos without the torso's x and y (22), qvel (23), cinert (14 x 10), "
                     "cvel (14 x 6), qfrc_actuator (23), cfrc_ext (14 x 6); the world body's rows "
                     "are included"},
                    1000, false));
  r.push_back(entry("door", make_door,
                    {{{"reaches for the handle", "reaches_handle", kMax}, {"turns the latch", "turns_latch", kMax},
                      {"pulls the door open", "pulls_open", kMax}, {"opens the door quickly", "opens_quickly", kMean},
                      {"smooth, natural hand motion", "smooth_motion", kMean}},
                     "Eq. 4: on success (hinge angle 1.35 rad) in `steps` steps, -steps/700 + "
                     "75/70 (1.0 at 50 steps or fewer, 0.5 at 400); 0 when the door is not opened",
                     "28 servo targets in [-1, 1] (clipped), each mapped to its joint's control "
                     "range: mid + a x half width (arm slide and rotations, wrist, 22 finger joints)",
                     "39 values: joint angles qpos[1:28] (27), latch angle, hinge angle, palm "
                     "position (3), handle position (3), palm - handle (3), door open (+1 past 1.0 "
                     "rad, else -1)"},
                    400, false));
  r.push_back(entry("loop", make_loop,
                    {driving_aspects(false), eq2, kDrivingActions, kDrivingObservation},
                    500, true));
  r.push_back(entry("pendulum", make_pendulum,
                    {{{"keeps the pole upright", "pole_upright", kMin},
                      {"keeps the cart near the middle", "cart_centred", kMean},
                      {"gentle, smooth pushes", "gentle_pushes", kMean}},
                     "the fraction of the 1000 steps the pole stayed within 0.2 rad of vertical",
                     "one force command in [-3, 3] (clipped), times gear 100, on the cart",
                     "4 values: cart position, pole angle, cart velocity, pole angular velocity"},
                    1000, true));
  return r;
}

}  // namespace

std::span<const EnvEntry> env_registry() {
  static const std::vector<EnvEntry> registry = build_registry();
  return registry;
}

const EnvEntry* find_env(std::string_view name) {
  for (const EnvEntry& e : env_registry()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::string env_names() {
  std::string out;
  for (const EnvEntry& e : env_registry()) out += (out.empty() ? "" : ", ") + std::string(e.name);
  return out;
}

std::unique_ptr<Env> make_env(std::string_view name) {
  const EnvEntry* e = find_env(name);
  if (!e) {
    throw std::invalid_argument(
        fmt::format("unknown environment `{}` (known: {})", name, env_names()));
  }
  return e->make();
}

}  // namespace rv::envs
