// ffr._core.Policy: a trained policy (ffr train's run folder or checkpoint) acting on
// observations from Python, through the same PolicyController that `ffr eval` uses.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "common.hpp"
#include "core/error.hpp"
#include "env/env.hpp"
#include "env/observation.hpp"
#include "learn/policy.hpp"

namespace ffr::python {
namespace {

/// `path`, once it is known to exist: FileNotFoundError otherwise.
const std::string& existing_policy(const std::string& path) {
  require_file("policy", checkpoint_path(path));
  return path;
}

class PyPolicy {
 public:
  explicit PyPolicy(const std::string& path) : controller_(existing_policy(path), true, 0) {
    begin_episode(0, controller_.info().modules);
  }

  /// Draws the coordination input of an episode of `modules` modules (CoPO's psi_i is
  /// drawn per episode; APPO's alpha_i is the learned one) and seeds the sampler.
  void begin_episode(std::uint64_t seed, int modules) {
    if (modules < 1 || modules > kMaxModules) {
      throw Error("modules must be in [1, " + std::to_string(kMaxModules) + "], got " + std::to_string(modules));
    }
    coordination_ = controller_.coordination(modules, seed);
  }

  /// `observations`: rows x observation size; `modules`: each row's module index.
  py::array_t<float> act(const py::handle& observations, const py::handle& modules, bool deterministic) {
    const int size = controller_.info().observation_size;
    auto obs = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(observations);
    if (!obs || obs.ndim() != 2 || obs.shape(1) != size) {
      const std::string got = obs && obs.ndim() == 2 ? std::to_string(obs.shape(1)) : "another shape";
      throw Error("observations must have shape (..., " + std::to_string(size) + "), got rows of " + got +
                  ": this policy was trained with observation size " + std::to_string(size));
    }
    const auto index = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(modules);
    const py::ssize_t rows = obs.shape(0);
    if (!index || index.ndim() != 1 || index.shape(0) != rows) throw Error("one module index per observation row");
    scratch_.assign(obs.data(), obs.data() + rows * size);
    for (py::ssize_t r = 0; r < rows; ++r) {
      const int i = index.data()[r];
      if (i < 0 || i >= static_cast<int>(coordination_.size())) {
        throw Error("module " + std::to_string(i) + " is not in the episode of " +
                    std::to_string(coordination_.size()) + " modules (begin_episode(seed, modules) sets the count)");
      }
      scratch_[static_cast<std::size_t>(r * size + obs::kCoordination)] = coordination_[static_cast<std::size_t>(i)];
    }
    py::array_t<float> actions({rows, py::ssize_t{Env::kActionSize}});
    const std::span<float> out(actions.mutable_data(), static_cast<std::size_t>(rows) * Env::kActionSize);
    {
      py::gil_scoped_release release;
      controller_.act(scratch_, deterministic, out);
    }
    return actions;
  }

  std::string algorithm() const { return name_of(controller_.settings().learn.algo); }
  std::string base() const { return name_of(controller_.settings().learn.base); }
  int observation_size() const { return controller_.info().observation_size; }
  int trained_modules() const { return controller_.info().modules; }
  std::string task() const { return controller_.settings().env.task.name; }
  std::vector<float> coordination() const { return coordination_; }

 private:
  PolicyController controller_;
  std::vector<float> coordination_;
  std::vector<float> scratch_;
};

}  // namespace

void bind_policy(py::module_& m) {
  py::class_<PyPolicy>(m, "Policy")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def("begin_episode", &PyPolicy::begin_episode, py::arg("seed"), py::arg("modules"))
      .def("act", &PyPolicy::act, py::arg("observations"), py::arg("modules"), py::arg("deterministic"))
      .def_property_readonly("algorithm", &PyPolicy::algorithm)
      .def_property_readonly("base", &PyPolicy::base)
      .def_property_readonly("observation_size", &PyPolicy::observation_size)
      .def_property_readonly("trained_modules", &PyPolicy::trained_modules)
      .def_property_readonly("task", &PyPolicy::task)
      .def_property_readonly("coordination", &PyPolicy::coordination);
}

}  // namespace ffr::python
