// revolvec's tasks from Python: what each task declares (tasks(), task()),
// and its simulator (Simulator), which revolvec/gym.py wraps in Gymnasium's
// calling convention. The simulator is the same C++ environment training
// uses (envs/core/env.h), so a Python user steps exactly the episodes
// revolvec trains and judges on.
#include "python/py_task.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <fstream>

#include "envs/registry.h"
#include "envs/schemas.h"
#include "python/py_errors.h"

namespace rv::py {

namespace pyb = pybind11;

namespace {

pyb::array_t<double> copy_of(std::span<const double> values) {
  pyb::array_t<double> a(static_cast<pyb::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

pyb::list variables_of(const Schema& schema) {
  pyb::list out;
  for (const auto* list : {&schema.variables, &schema.slices}) {
    for (const SchemaVariable& v : *list) {
      pyb::dict d;
      d["name"] = v.name;
      d["type"] = to_string(v.type);
      d["unit"] = v.unit;
      d["description"] = v.description;
      d["slot"] = v.slot;
      d["size"] = v.type.width();
      d["slice_of"] = v.slice_of ? pyb::object(pyb::str(*v.slice_of)) : pyb::object(pyb::none());
      out.append(d);
    }
  }
  return out;
}

// The text of the task's schema.toml (a variant's is its base's).
std::string schema_text(const envs::Task& task) {
  const envs::TaskSpec& spec = task.spec();
  if (!task.builtin()) {
    std::ifstream in(spec.folder + "/schema.toml", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  for (const std::string& name : {spec.task.name, spec.task.variant_of}) {
    for (const EmbeddedFile& f : envs::embedded_schemas()) {
      if (f.name == name) return std::string(f.text);
    }
  }
  return "";
}

pyb::dict describe(const envs::Task& task) {
  const envs::TaskInfo& info = task.info();
  pyb::dict d;
  d["name"] = task.name();
  d["reference"] = task.reference();
  d["builtin"] = task.builtin();
  d["simulated"] = task.simulated();
  d["title"] = info.title;
  d["description"] = info.description;
  d["fitness"] = info.fitness;
  d["actions"] = info.actions;
  d["observation"] = info.observation;
  d["aspects"] = info.aspects;
  d["max_episode_steps"] = info.max_episode_steps;
  d["expert"] = task.expert_program();
  const Schema* schema = task.schemas().find(task.name());
  d["variables"] = schema ? variables_of(*schema) : pyb::list();
  d["slot_count"] = schema ? schema->slot_count : 0;
  d["task_toml"] = task.spec().task_toml;
  d["schema_text"] = schema_text(task);
  return d;
}

std::shared_ptr<const envs::Task> load(const std::string& name_or_dir) {
  try {
    return envs::load_task(name_or_dir);
  } catch (const envs::TaskError& e) {
    throw pyb::value_error(e.what());
  }
}

// One simulator instance; reset and step copy the arrays out, so the
// values a caller keeps never change under it.
class Simulator {
 public:
  explicit Simulator(const std::string& name_or_dir) : task_(load(name_or_dir)) {
    if (!task_->simulated()) {
      throw pyb::value_error("task '" + task_->name() + "' has no simulator (an external trainer trains it)");
    }
    env_ = task_->make_env();
  }
  pyb::tuple reset(uint64_t seed) {
    env_->reset(seed);
    return pyb::make_tuple(copy_of(env_->observation()), copy_of(env_->variables()));
  }
  pyb::tuple step(const pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>& action) {
    envs::StepResult r;
    {
      std::span<const double> a(action.data(), static_cast<std::size_t>(action.size()));
      pyb::gil_scoped_release release;
      r = env_->step(a);
    }
    return pyb::make_tuple(copy_of(env_->observation()), copy_of(env_->variables()), env_->reward(),
                           r.terminated, r.truncated);
  }
  pyb::dict space() const {
    const envs::Space& s = env_->action_space();
    pyb::dict d;
    d["kind"] = s.kind == envs::SpaceKind::Box ? "box" : "discrete";
    d["n"] = s.n;
    d["low"] = s.low;
    d["high"] = s.high;
    return d;
  }
  const envs::Task& task() const { return *task_; }
  const envs::Env& env() const { return *env_; }

 private:
  std::shared_ptr<const envs::Task> task_;
  std::unique_ptr<envs::Env> env_;
};

}  // namespace

void bind_task(pyb::module_& m) {
  m.def("_tasks", [] {
    pyb::list out;
    for (const auto& task : envs::builtin_tasks()) out.append(describe(*task));
    return out;
  });
  m.def("_task", [](const std::string& name_or_dir) { return describe(*load(name_or_dir)); });
  pyb::class_<Simulator>(m, "_Simulator")
      .def(pyb::init<const std::string&>())
      .def("reset", &Simulator::reset)
      .def("step", &Simulator::step)
      .def("action_space", &Simulator::space)
      .def("expert_reward", [](const Simulator& s) { return s.env().expert_reward(); })
      .def_property_readonly("name", [](const Simulator& s) { return s.task().name(); })
      .def_property_readonly("observation_size", [](const Simulator& s) { return s.env().observation_size(); })
      .def_property_readonly("info", [](const Simulator& s) { return describe(s.task()); })
      .def_property_readonly("step_seconds", [](const Simulator& s) { return s.env().step_seconds(); });
}

}  // namespace rv::py
