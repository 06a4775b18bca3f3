// The `ffr._core` extension: Env, BatchEnv, shapes and episode records for Python. The
// Pythonic API (PettingZoo's Parallel API, spaces) is python/ffr/__init__.py, on top.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "common.hpp"
#include "core/error.hpp"
#include "core/file_io.hpp"
#include "env/batch_env.hpp"
#include "env/env.hpp"
#include "env/observation.hpp"
#include "env/record.hpp"
#include "env/settings.hpp"
#include "env/shape_io.hpp"
#include "env/shapes.hpp"
#include "env/task.hpp"
#include "render/render.hpp"

namespace ffr::python {
namespace {

EnvSettings settings_for(const std::string& task, int modules, const std::string& config,
                         const std::vector<std::string>& overrides) {
  require_file("settings", config);
  std::vector<std::string> all = {"task.name=" + task, "task.modules=" + std::to_string(modules)};
  all.insert(all.end(), overrides.begin(), overrides.end());
  return load_env_settings(config, all);
}

/// `actions` as a float32 C-contiguous array of exactly `shape`; the values are Env's to check.
py::array_t<float, py::array::c_style | py::array::forcecast> checked_actions(const py::handle& actions,
                                                                              std::vector<py::ssize_t> shape) {
  auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(actions);
  if (!a) throw Error("actions must be an array of numbers");
  std::vector<py::ssize_t> got(a.shape(), a.shape() + a.ndim());
  if (got != shape) {
    std::string want, have;
    for (py::ssize_t s : shape) want += (want.empty() ? "" : ", ") + std::to_string(s);
    for (py::ssize_t s : got) have += (have.empty() ? "" : ", ") + std::to_string(s);
    throw Error("actions must have shape (" + want + "), got (" + have + ")");
  }
  return a;
}

/// The metrics as a dict, through their JSON form: one field list (to_json) for both.
py::dict metrics_dict(const EpisodeMetrics& m) {
  nlohmann::json j;
  to_json(j, m);
  return py::module_::import("json").attr("loads")(j.dump());
}

py::dict shape_dict(const Configuration& c) {
  py::array_t<double> positions({static_cast<py::ssize_t>(c.size()), py::ssize_t{2}});
  auto p = positions.mutable_unchecked<2>();
  for (int i = 0; i < c.size(); ++i) p(i, 0) = c.positions[i].x(), p(i, 1) = c.positions[i].y();
  py::dict d;
  d["name"] = c.name;
  d["radius"] = c.radius;
  d["positions"] = positions;
  d["parents"] = c.parents;
  return d;
}

/// One environment, as ParallelEnv drives it.
class PyEnv {
 public:
  PyEnv(const std::string& task, int modules, const std::string& config, const std::vector<std::string>& overrides)
      : settings_(settings_for(task, modules, config, overrides)),
        env_(std::make_shared<const Task>(make_task(settings_.task, settings_.world.radius)), settings_) {}

  void reset(std::uint64_t seed) { env_.reset(seed); }
  void step(const py::handle& actions) {
    const auto a = checked_actions(actions, {env_.size(), Env::kActionSize});
    py::gil_scoped_release release;
    env_.step({a.data(), static_cast<std::size_t>(a.size())});
  }
  py::array_t<float> observations(py::handle self) const {
    return view(env_.observations(), {env_.size(), env_.observation_size()}, self);
  }
  py::array_t<float> rewards(py::handle self) const { return view(env_.rewards(), {env_.size()}, self); }
  py::array_t<float> mean_field_rewards(py::handle self) const {
    return view(env_.mean_field_rewards(), {env_.size()}, self);
  }
  /// How many conflicts each module caused in the last step: the log's last entries.
  std::vector<int> step_conflicts() const {
    std::vector<int> counts(env_.size(), 0);
    const auto& events = env_.events();
    for (auto e = events.rbegin(); e != events.rend() && e->step == env_.step_count(); ++e) ++counts[e->cause];
    return counts;
  }
  std::vector<bool> terminated_modules() const {
    std::vector<bool> t(env_.size());
    for (int i = 0; i < env_.size(); ++i) t[i] = (env_.terminated_modules() & module_bit(i)) != 0;
    return t;
  }

  /// (low, high) of each observation entry (observation_bounds: ±inf where unbounded).
  py::tuple observation_bounds() const {
    const ObservationBounds b = ffr::observation_bounds(settings_.observation);
    return py::make_tuple(py::array_t<float>(py::ssize_t(b.low.size()), b.low.data()),
                          py::array_t<float>(py::ssize_t(b.high.size()), b.high.data()));
  }

  int modules() const { return env_.size(); }
  int observation_size() const { return env_.observation_size(); }
  int t_max() const { return settings_.episode.t_max; }
  int step_count() const { return env_.step_count(); }
  bool done() const { return env_.done(); }
  bool truncated() const { return env_.truncated(); }
  py::dict metrics() const { return metrics_dict(env_.metrics()); }
  py::array_t<std::uint8_t> render(int pixels_per_unit, bool labels) const {
    RenderOptions options;
    options.pixels_per_unit = pixels_per_unit;
    options.labels = labels;
    RgbImage image;
    {
      py::gil_scoped_release release;
      image = render_frame(env_, options);
    }
    py::array_t<std::uint8_t> rgb({py::ssize_t{image.height}, py::ssize_t{image.width}, py::ssize_t{3}});
    std::copy(image.pixels.begin(), image.pixels.end(), rgb.mutable_data());
    return rgb;
  }

 private:
  EnvSettings settings_;
  Env env_;
};

/// ffr::BatchEnv with numpy views of its buffers.
class PyBatchEnv {
 public:
  PyBatchEnv(const std::string& task, int worlds, int modules, int threads, std::uint64_t seed,
             const std::string& config, const std::vector<std::string>& overrides) {
    if (worlds < 1 || worlds > 4096) throw Error("worlds must be in [1, 4096], got " + std::to_string(worlds));
    if (threads < 1 || threads > 256) throw Error("threads must be in [1, 256], got " + std::to_string(threads));
    const EnvSettings s = settings_for(task, modules, config, overrides);
    env_ = std::make_unique<BatchEnv>(std::make_shared<const Task>(make_task(s.task, s.world.radius)), s, worlds,
                                      threads, seed);
  }

  void reset(std::uint64_t round) {
    py::gil_scoped_release release;
    env_->reset(round);
  }
  void step(const py::handle& actions) {
    const auto a = checked_actions(actions, {env_->worlds(), env_->modules(), Env::kActionSize});
    py::gil_scoped_release release;
    env_->step({a.data(), static_cast<std::size_t>(a.size())});
  }
  py::array_t<float> observations(py::handle self) const {
    return view(env_->observations(), {env_->worlds(), env_->modules(), env_->observation_size()}, self);
  }
  py::array_t<float> rewards(py::handle self) const {
    return view(env_->rewards(), {env_->worlds(), env_->modules()}, self);
  }
  py::array_t<float> mean_field_rewards(py::handle self) const {
    return view(env_->mean_field_rewards(), {env_->worlds(), env_->modules()}, self);
  }
  py::array_t<std::uint8_t> dones(py::handle self) const { return view(env_->dones(), {env_->worlds()}, self); }
  py::array_t<std::uint8_t> truncations(py::handle self) const {
    return view(env_->truncations(), {env_->worlds()}, self);
  }
  py::array_t<std::uint8_t> active(py::handle self) const {
    return view(env_->active(), {env_->worlds(), env_->modules()}, self);
  }
  py::dict final_metrics(int world) const {
    if (world < 0 || world >= env_->worlds()) throw Error("world " + std::to_string(world) + " does not exist");
    return metrics_dict(env_->final_metrics(world));
  }
  int worlds() const { return env_->worlds(); }
  int modules() const { return env_->modules(); }
  int observation_size() const { return env_->observation_size(); }
  std::int64_t episodes_finished() const { return env_->episodes_finished(); }

 private:
  std::unique_ptr<BatchEnv> env_;
};

/// One value per frame and module, (frames, N[, 2]), read by `field`; None when a frame
/// lacks it (a record written before the field was kept).
template <class T, int Width, class Field>
py::object per_frame(const EpisodeRecord& r, Field field) {
  const auto frames = static_cast<py::ssize_t>(r.frames.size());
  const auto n = static_cast<py::ssize_t>(r.size());
  for (const RecordedFrame& f : r.frames) {
    if (static_cast<py::ssize_t>(field(f).size()) != n) return py::none();
  }
  std::vector<py::ssize_t> shape{frames, n};
  if constexpr (Width > 1) shape.push_back(Width);
  py::array_t<T> out(shape);
  T* data = out.mutable_data();
  for (const RecordedFrame& f : r.frames) {
    for (const auto& value : field(f)) {
      if constexpr (Width > 1) {
        *data++ = static_cast<T>(value.x());
        *data++ = static_cast<T>(value.y());
      } else {
        *data++ = static_cast<T>(value);
      }
    }
  }
  return out;
}

py::dict read_episode(const std::string& path) {
  require_file("episode", path);
  const EpisodeRecord r = episode_from_json(read_json(path), path);
  const auto frames = static_cast<py::ssize_t>(r.frames.size());
  const auto n = static_cast<py::ssize_t>(r.size());
  py::array_t<double> positions({frames, n, py::ssize_t{2}});
  py::array_t<int> parents({frames, n}), steps({frames});
  py::array_t<bool> terminated({frames, n});
  auto p = positions.mutable_unchecked<3>();
  auto q = parents.mutable_unchecked<2>();
  auto t = terminated.mutable_unchecked<2>();
  auto s = steps.mutable_unchecked<1>();
  for (py::ssize_t f = 0; f < frames; ++f) {
    const RecordedFrame& frame = r.frames[static_cast<std::size_t>(f)];
    s(f) = frame.step;
    for (py::ssize_t i = 0; i < n; ++i) {
      p(f, i, 0) = frame.positions[i].x();
      p(f, i, 1) = frame.positions[i].y();
      q(f, i) = frame.parents[i];
      t(f, i) = (frame.terminated & module_bit(static_cast<int>(i))) != 0;
    }
  }
  py::array_t<double> goals({n, py::ssize_t{2}});
  auto g = goals.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) g(i, 0) = r.goals[i].x(), g(i, 1) = r.goals[i].y();
  py::list events;
  for (const ConflictEvent& e : r.events) {
    events.append(py::dict(py::arg("step") = e.step, py::arg("kind") = std::string(to_string(e.kind)),
                           py::arg("cause") = e.cause, py::arg("other") = e.other));
  }
  py::dict d;
  d["task"] = r.task;
  d["seed"] = r.seed;
  d["radius"] = r.radius;
  d["dt"] = r.dt;
  d["goals"] = goals;
  d["target_parents"] = r.target_parents;
  d["steps"] = steps;
  d["positions"] = positions;
  d["parents"] = parents;
  d["terminated"] = terminated;
  d["controller"] = r.controller;
  d["velocities"] = per_frame<double, 2>(r, [](const RecordedFrame& f) -> const auto& { return f.velocities; });
  d["rewards"] = per_frame<float, 1>(r, [](const RecordedFrame& f) -> const auto& { return f.rewards; });
  d["coordination"] = per_frame<float, 1>(r, [](const RecordedFrame& f) -> const auto& { return f.coordination; });
  d["events"] = events;
  d["metrics"] = metrics_dict(r.metrics);
  return d;
}

}  // namespace
}  // namespace ffr::python

PYBIND11_MODULE(_core, m) {
  using namespace ffr::python;
  m.doc() = "ffr's simulator for Python (the API is the ffr package)";
  py::register_exception<ffr::Error>(m, "Error", PyExc_ValueError);
  m.attr("action_size") = ffr::Env::kActionSize;

  py::class_<PyEnv>(m, "Env")
      .def(py::init<const std::string&, int, const std::string&, const std::vector<std::string>&>(),
           py::arg("task"), py::arg("modules"), py::arg("config"), py::arg("overrides"))
      .def("reset", &PyEnv::reset, py::arg("seed"))
      .def("step", &PyEnv::step, py::arg("actions"))
      .def("observations", [](py::object self) { return self.cast<const PyEnv&>().observations(self); })
      .def("rewards", [](py::object self) { return self.cast<const PyEnv&>().rewards(self); })
      .def("mean_field_rewards", [](py::object self) { return self.cast<const PyEnv&>().mean_field_rewards(self); })
      .def("step_conflicts", &PyEnv::step_conflicts)
      .def("terminated_modules", &PyEnv::terminated_modules)
      .def("metrics", &PyEnv::metrics)
      .def("render", &PyEnv::render, py::arg("pixels_per_unit"), py::arg("labels"))
      .def("observation_bounds", &PyEnv::observation_bounds)
      .def_property_readonly("modules", &PyEnv::modules)
      .def_property_readonly("observation_size", &PyEnv::observation_size)
      .def_property_readonly("t_max", &PyEnv::t_max)
      .def_property_readonly("step_count", &PyEnv::step_count)
      .def_property_readonly("done", &PyEnv::done)
      .def_property_readonly("truncated", &PyEnv::truncated);

  py::class_<PyBatchEnv>(m, "BatchEnv")
      .def(py::init<const std::string&, int, int, int, std::uint64_t, const std::string&,
                    const std::vector<std::string>&>(),
           py::arg("task"), py::arg("worlds"), py::arg("modules"), py::arg("threads"), py::arg("seed"),
           py::arg("config"), py::arg("overrides"))
      .def("reset", &PyBatchEnv::reset, py::arg("round") = 0)
      .def("step", &PyBatchEnv::step, py::arg("actions"))
      .def_property_readonly("observations",
                             [](py::object self) { return self.cast<const PyBatchEnv&>().observations(self); })
      .def_property_readonly("rewards", [](py::object self) { return self.cast<const PyBatchEnv&>().rewards(self); })
      .def_property_readonly("mean_field_rewards",
                             [](py::object self) { return self.cast<const PyBatchEnv&>().mean_field_rewards(self); })
      .def_property_readonly("dones", [](py::object self) { return self.cast<const PyBatchEnv&>().dones(self); })
      .def_property_readonly("truncations",
                             [](py::object self) { return self.cast<const PyBatchEnv&>().truncations(self); })
      .def_property_readonly("active", [](py::object self) { return self.cast<const PyBatchEnv&>().active(self); })
      .def("final_metrics", &PyBatchEnv::final_metrics, py::arg("world"))
      .def_property_readonly("worlds", &PyBatchEnv::worlds)
      .def_property_readonly("modules", &PyBatchEnv::modules)
      .def_property_readonly("observation_size", &PyBatchEnv::observation_size)
      .def_property_readonly("episodes_finished", &PyBatchEnv::episodes_finished);

  m.def(
      "generate_shape",
      [](const std::string& name, int modules) { return shape_dict(ffr::make_builtin_shape(name, modules)); },
      py::arg("name"), py::arg("modules"));
  m.def(
      "load_shape",
      [](const std::string& path) {
        require_file("shape file", path);
        return shape_dict(ffr::load_configuration(path));
      },
      py::arg("path"));
  m.def("read_episode", &read_episode, py::arg("path"));
  bind_policy(m);
}
