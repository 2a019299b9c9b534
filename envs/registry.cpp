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

namespace {

std::string_view expert_text(std::string_view name) {
  for (const EmbeddedFile& f : embedded_experts()) {
    if (f.name == name) return f.text;
  }
  throw std::logic_error(fmt::format("no expert reward embedded for `{}`", name));
}

EnvEntry entry(std::string_view name, std::unique_ptr<Env> (*make)(),
               std::vector<std::string> aspects, std::string fitness, int max_steps, bool small) {
  const Schema* schema = builtin_schemas().find(name);
  if (!schema) throw std::logic_error(fmt::format("no schema for environment `{}`", name));
  EnvEntry e{name, make, {}, expert_text(name), small};
  e.task = {std::string(name), schema->title, schema->description, std::move(aspects),
            std::move(fitness), max_steps};
  return e;
}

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
                    {"collision avoidance", "lane keeping", "managing consistent speed",
                     "smooth steering", "intersection and turn handling"},
                    eq2, 1000, false));
  r.push_back(entry("humanoid", make_humanoid,
                    {"stays upright", "forward speed", "human-like gait", "natural arm movement",
                     "keeps a straight course"},
                    "Eq. 3: the mean forward velocity of the centre of mass over the episode if the "
                    "humanoid stayed upright for all 1000 steps, else 0",
                    1000, false));
  r.push_back(entry("door", make_door,
                    {"reaches for the handle", "turns the latch", "pulls the door open",
                     "opens the door quickly", "smooth, natural hand motion"},
                    "Eq. 4: on success (hinge angle 1.35 rad) in `steps` steps, -steps/700 + 75/70 "
                    "(1.0 at 50 steps or fewer, 0.5 at 400); 0 when the door is not opened",
                    400, false));
  r.push_back(entry("loop", make_loop,
                    {"lane keeping", "managing consistent speed", "smooth steering",
                     "corner handling"},
                    eq2, 500, true));
  r.push_back(entry("pendulum", make_pendulum,
                    {"keeps the pole upright", "keeps the cart near the middle", "gentle, smooth pushes"},
                    "the fraction of the 1000 steps the pole stayed within 0.2 rad of vertical",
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
