// The named scenarios (sim/scenario_registry.hpp): the papers' pieces and the registry Python builds
// them from (_scenario_setup) and runs with its own simulate. Only the registry: the C++ runs
// (run_scenario, sim/scenarios.hpp) would compile simulate() for eight more (model, input) pairs with
// every method (about 300 s of g++ time) for the same trajectories the bound simulate gives.
#include <string>
#include <type_traits>
#include <variant>

#include "analysis/analysis_once.hpp"

#include <quadcopter/sim/scenario_registry.hpp>

#include "common.hpp"

namespace qcb {

void bind_scenarios(py::module_& m) {
  m.def("tang_phelps_printed_model", &quadcopter::tang_phelps_printed_model, py::arg("params") = Params{},
        "Tang & Phelps' printed A, B (Appendix A) as a LinearModel on squared rotor speeds.");
  m.def("tang_phelps_lqr_controller", &quadcopter::tang_phelps_lqr_controller, py::arg("model"),
        "Their LQR (Q = I, R = I) on the printed matrices, for a LinearModel.");
  m.def("luukkonen_pd_initial_state", &quadcopter::luukkonen_pd_initial_state,
        "Section 4's initial state: z = 1 m, angles 10 deg.");
  m.def("luukkonen_feedforward_plan", &quadcopter::luukkonen_feedforward_plan, "Section 5.1's plan (a=1, b=0.5, c=2 along x).");
  m.def("luukkonen_integrated_pd_plan", &quadcopter::luukkonen_integrated_pd_plan, "Section 5.2's plan.");
  m.def("luukkonen_checkpoints", []() {
    Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> a(quadcopter::luukkonen_checkpoints().size(), 3);
    for (std::size_t i = 0; i < quadcopter::luukkonen_checkpoints().size(); ++i)
      a.row(static_cast<Eigen::Index>(i)) = quadcopter::luukkonen_checkpoints()[i].transpose();
    return a;
  }, "Fig. 14's checkpoints (n, 3) [m]; the last is the destination.");
  m.def("luukkonen_checkpoint_wind", &quadcopter::luukkonen_checkpoint_wind,
        py::arg("seed") = quadcopter::kCheckpointWindSeed, "The checkpoint flight's wind field.");
  m.attr("CHECKPOINT_WIND_SEED") = quadcopter::kCheckpointWindSeed;
  py::list specs;
  for (const auto& s : quadcopter::scenario_specs()) {
    py::dict d;
    d["name"] = s.name;
    d["description"] = s.description;
    d["t_final"] = s.t_final;
    d["dt"] = s.dt;
    d["method"] = quadcopter::to_string(s.method);
    d["control"] = quadcopter::to_string(s.control);
    d["record_every"] = s.record_every;
    d["states"] = s.states;
    specs.append(d);
  }
  m.attr("SCENARIO_SPECS") = py::tuple(specs);
  m.def(
      "_scenario_setup",
      [](const std::string& name, const Params& p) {
        const quadcopter::ScenarioSetup s = quadcopter::scenario_setup(name, p);
        py::object model = std::visit([](const auto& mod) { return py::cast(mod); }, s.model);
        py::object input = std::visit(
            [](const auto& in) -> py::object {
              using In = std::decay_t<decltype(in)>;
              if constexpr (std::is_same_v<In, quadcopter::ConstantInput<Input>>)
                return py::cast(Input(in.value));
              else
                return py::cast(in);
            },
            s.input);
        return py::make_tuple(model, Eigen::VectorXd(s.x0), input);
      },
      py::arg("name"), py::arg("params") = Params{},
      "(model, x0, input) of a named scenario: the objects of its one C++ definition, a fresh input each call.");

  const quadcopter::OpenLoopSteps d;
  m.def(
      "luukkonen_open_loop_schedule",
      [](const Params& p, double climb, double roll, double pitch, double yaw) {
        return quadcopter::luukkonen_open_loop_schedule(p, {climb, roll, pitch, yaw});
      },
      py::arg("params") = Params{}, py::kw_only(), py::arg("climb") = d.climb, py::arg("roll") = d.roll,
      py::arg("pitch") = d.pitch, py::arg("yaw") = d.yaw, R"doc(
Rotor-speed schedule of Luukkonen (2011) section 3: eight 0.25 s phases around hover (climb and stop,
roll and stop, pitch and stop, yaw and stop), then hover. The steps [rad/s] are this engine's choice
(the paper prints none), tuned to its reported outcomes.
)doc");
}

}  // namespace qcb
