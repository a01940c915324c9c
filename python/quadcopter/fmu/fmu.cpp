// The FMI 2.0 functions of the engine's FMU (quadcopter.fmu builds it; docs/export.md): co-simulation
// (fmi2DoStep: RK4 sub-steps or CVODE inside, fmu_instance.hpp) and model exchange
// (fmi2GetDerivatives: the model's own derivative; one event indicator, the height above the ground
// plane, where the ground contact's normal force switches on). Compiled against the FMI 2.0 headers
// that fmpy ships (fmpy/c-code), with the headers of include/quadcopter for the model.
//
// Every function catches whatever the engine throws: a bad value is an fmi2Error with a logged
// message, never a crash. Parameters are fixed: settable until fmi2ExitInitializationMode, which
// validates them with the engine's Params validation (the model's constructor) and the initial
// state as simulate() does.
#include <cmath>
#include <cstring>
#include <exception>
#include <initializer_list>
#include <new>
#include <string>

#include "fmi2Functions.h"
#include "fmu_instance.hpp"

namespace {

using qcfmu::Instance;

enum class Phase { instantiated, initialization, stepping, event, continuous, terminated, failed };

struct Component {
  Instance in;
  std::string name;
  fmi2CallbackFunctions cb{};
  bool logging = false;
  bool cosim = true;
  Phase phase = Phase::instantiated;
  double measure = 1.0;  // model exchange: the singularity measure at the last accepted state
};

Component* as(fmi2Component c) { return static_cast<Component*>(c); }

void log(Component* c, fmi2Status status, const char* category, const std::string& msg) {
  if (!c->cb.logger) return;
  if (status < fmi2Error && !c->logging) return;  // errors are always reported
  c->cb.logger(c->cb.componentEnvironment, c->name.c_str(), status, category, "%s", msg.c_str());
}

fmi2Status error(Component* c, const std::string& msg, bool fatal = false) {
  if (fatal) c->phase = Phase::failed;
  log(c, fmi2Error, "logStatusError", msg);
  return fmi2Error;
}

/// Runs `body` (returning fmi2Status) with every C++ exception turned into fmi2Error.
template <class F>
fmi2Status guarded(fmi2Component comp, const char* what, F&& body) {
  if (!comp) return fmi2Error;
  Component* c = as(comp);
  try {
    return body(c);
  } catch (const std::exception& e) {
    return error(c, std::string(what) + ": " + e.what());
  } catch (...) {
    return error(c, std::string(what) + ": unknown C++ exception");
  }
}

bool before_exit_init(const Component* c) {
  return c->phase == Phase::instantiated || c->phase == Phase::initialization;
}

/// The variable of value reference vr: a pointer to its storage, or nullptr for a calculated one.
double* storage(Instance& in, fmi2ValueReference vr) {
  using namespace qcfmu;
  if (vr < static_cast<unsigned>(QCFMU_N_PARAMS)) return &quadcopter::param_at(in.p, vr);
  if (vr == kVrStep) return &in.step;
  if (vr == kVrRtol) return &in.rtol;
  if (vr == kVrAtol) return &in.atol;
  if (vr >= kVrWind && vr < kVrWind + 3) return &in.wind[vr - kVrWind];
  if (vr >= kVrState && vr < kVrState + kStates) return &in.x[vr - kVrState];
  if (vr >= kVrInput && vr < kVrInput + kInputs) return &in.u[vr - kVrInput];
  return nullptr;
}

/// Sets one variable; fmi2Error with the reason when the value or the moment is not allowed.
fmi2Status set_one(Component* c, fmi2ValueReference vr, double v) {
  using namespace qcfmu;
  Instance& in = c->in;
  if (vr >= kVrEnd) return error(c, "fmi2SetReal: unknown value reference " + std::to_string(vr));
  double* slot = storage(in, vr);
  if (!slot) return error(c, "fmi2SetReal: value reference " + std::to_string(vr) + " is calculated, not settable");
  const bool param = vr < static_cast<unsigned>(QCFMU_N_PARAMS), input = vr >= kVrInput && vr < kVrInput + kInputs;
  if (!input && !before_exit_init(c))
    return error(c, "fmi2SetReal: value reference " + std::to_string(vr) +
                        " is a parameter or start value, settable only before fmi2ExitInitializationMode");
  if (param) {
    try {
      quadcopter::check_param(quadcopter::kParamInfos[vr], v);  // the field's own rule (omega_max may be +inf)
    } catch (const std::invalid_argument& e) {
      return error(c, std::string("fmi2SetReal: ") + e.what());
    }
  } else if (!std::isfinite(v)) {
    return error(c, "fmi2SetReal: value reference " + std::to_string(vr) + " set to a non-finite value");
  }
  *slot = v;
  if (param || (vr >= kVrWind && vr < kVrWind + 3)) in.parameters_changed();
  return fmi2OK;
}

fmi2Status get_all(Component* c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  using namespace qcfmu;
  Instance& in = c->in;
  bool have_dx = false, have_imu = false;
  State dx;
  quadcopter::sensors::ImuReading imu;
  for (size_t i = 0; i < nvr; ++i) {
    const fmi2ValueReference r = vr[i];
    if (r >= kVrEnd) return error(c, "fmi2GetReal: unknown value reference " + std::to_string(r));
    if (const double* slot = storage(in, r)) {
      value[i] = *slot;
    } else if (r >= kVrDerivative && r < kVrDerivative + kStates) {
      if (!have_dx) dx = in.derivative(), have_dx = true;
      value[i] = dx[r - kVrDerivative];
    } else {
      if (!have_imu) imu = in.imu(), have_imu = true;
      const unsigned k = r - kVrImu;
      value[i] = k < 3 ? imu.accel[k] : imu.gyro[k - 3];
    }
  }
  return fmi2OK;
}

fmi2Status none_of_type(fmi2Component comp, size_t nvr, const char* fn) {
  if (!comp) return fmi2Error;
  return nvr == 0 ? fmi2OK : error(as(comp), std::string(fn) + ": the FMU has no variables of this type");
}

fmi2Status unsupported(fmi2Component comp, const char* fn) {
  if (!comp) return fmi2Error;
  return error(as(comp), std::string(fn) + " is not supported by this FMU (see its capability flags)");
}

/// The call `fn` moves the instance from one of the phases `from` to `to` (fmi2Error in any other).
fmi2Status transition(fmi2Component comp, const char* fn, std::initializer_list<Phase> from, Phase to) {
  return guarded(comp, fn, [&](Component* c) {
    for (const Phase p : from) {
      if (c->phase != p) continue;
      c->phase = to;
      return fmi2OK;
    }
    return error(c, std::string(fn) + ": not allowed in the instance's current state");
  });
}

/// The status `kind` (the only one of its type this FMU reports is `only`): *value = get(c).
template <class T, class F>
fmi2Status one_status(fmi2Component comp, const char* fn, fmi2StatusKind kind, fmi2StatusKind only, T* value, F get) {
  return guarded(comp, fn, [&](Component* c) {
    if (kind != only) return error(c, std::string(fn) + ": this FMU reports no other status of this type");
    *value = get(c);
    return fmi2OK;
  });
}

}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean on, size_t, const fmi2String[]) {
  if (!comp) return fmi2Error;
  as(comp)->logging = on != fmi2False;
  return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String, 
                              const fmi2CallbackFunctions* functions, fmi2Boolean, fmi2Boolean logging) {
  auto report = [&](const char* msg) {
    if (functions && functions->logger)
      functions->logger(functions->componentEnvironment, name ? name : "", fmi2Error, "logStatusError", "%s", msg);
  };
  if (!guid || std::strcmp(guid, QCFMU_GUID) != 0) {
    report("fmi2Instantiate: the GUID does not match this FMU's binary (" QCFMU_GUID ")");
    return nullptr;
  }
  try {
    auto* c = new Component();
    c->name = name ? name : "";
    if (functions) c->cb = *functions;
    c->logging = logging != fmi2False;
    c->cosim = type == fmi2CoSimulation;
    return c;
  } catch (const std::exception& e) {
    report(e.what());
    return nullptr;
  }
}

void fmi2FreeInstance(fmi2Component comp) { delete as(comp); }

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stop_defined, fmi2Real stop) {
  return guarded(comp, "fmi2SetupExperiment", [&](Component* c) {
    if (c->phase != Phase::instantiated) return error(c, "fmi2SetupExperiment: only after fmi2Instantiate");
    if (!std::isfinite(start)) return error(c, "fmi2SetupExperiment: the start time must be finite");
    c->in.t = start;
    c->in.stop_time = stop_defined ? stop : NAN;
    if (tol_defined && QCFMU_CVODE) c->in.rtol = tol;  // the importer's tolerance is CVODE's rtol
    return fmi2OK;
  });
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
  return transition(comp, "fmi2EnterInitializationMode", {Phase::instantiated}, Phase::initialization);
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
  return guarded(comp, "fmi2ExitInitializationMode", [&](Component* c) {
    if (c->phase != Phase::initialization) return error(c, "fmi2ExitInitializationMode: not in initialization mode");
    try {
      const auto& model = c->in.model();  // the engine's Params validation
      quadcopter::validate_initial_state(model, c->in.x);
      if (c->cosim) c->in.validate_solver();
      c->measure = quadcopter::detail::singularity_measure_of(model, c->in.x);
    } catch (const std::invalid_argument& e) {
      return error(c, std::string("fmi2ExitInitializationMode: ") + e.what());
    }
    c->phase = c->cosim ? Phase::stepping : Phase::event;
    return fmi2OK;
  });
}

fmi2Status fmi2Terminate(fmi2Component comp) {
  return guarded(comp, "fmi2Terminate", [&](Component* c) {
    c->phase = Phase::terminated;
    return fmi2OK;
  });
}

fmi2Status fmi2Reset(fmi2Component comp) {
  return guarded(comp, "fmi2Reset", [&](Component* c) {
    c->in.reset();
    c->phase = Phase::instantiated;
    return fmi2OK;
  });
}

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  return guarded(comp, "fmi2GetReal", [&](Component* c) { return get_all(c, vr, nvr, value); });
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
  return guarded(comp, "fmi2SetReal", [&](Component* c) {
    if (c->phase == Phase::terminated || c->phase == Phase::failed)
      return error(c, "fmi2SetReal: the instance is terminated or failed (fmi2Reset it)");
    for (size_t i = 0; i < nvr; ++i)
      if (const fmi2Status s = set_one(c, vr[i], value[i]); s != fmi2OK) return s;
    return fmi2OK;
  });
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference[], size_t n, fmi2Integer[]) {
  return none_of_type(c, n, "fmi2GetInteger");
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference[], size_t n, fmi2Boolean[]) {
  return none_of_type(c, n, "fmi2GetBoolean");
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference[], size_t n, fmi2String[]) {
  return none_of_type(c, n, "fmi2GetString");
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference[], size_t n, const fmi2Integer[]) {
  return none_of_type(c, n, "fmi2SetInteger");
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference[], size_t n, const fmi2Boolean[]) {
  return none_of_type(c, n, "fmi2SetBoolean");
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference[], size_t n, const fmi2String[]) {
  return none_of_type(c, n, "fmi2SetString");
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate*) { return unsupported(c, "fmi2GetFMUstate"); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate) { return unsupported(c, "fmi2SetFMUstate"); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate*) { return unsupported(c, "fmi2FreeFMUstate"); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate, size_t*) {
  return unsupported(c, "fmi2SerializedFMUstateSize");
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate, fmi2Byte[], size_t) {
  return unsupported(c, "fmi2SerializeFMUstate");
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte[], size_t, fmi2FMUstate*) {
  return unsupported(c, "fmi2DeSerializeFMUstate");
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2ValueReference[],
                                        size_t, const fmi2Real[], fmi2Real[]) {
  return unsupported(c, "fmi2GetDirectionalDerivative");
}

// --- Model exchange ----------------------------------------------------------------------------

fmi2Status fmi2EnterEventMode(fmi2Component comp) {
  return transition(comp, "fmi2EnterEventMode", {Phase::continuous, Phase::event}, Phase::event);
}

fmi2Status fmi2NewDiscreteStates(fmi2Component comp, fmi2EventInfo* info) {
  return guarded(comp, "fmi2NewDiscreteStates", [&](Component* c) {
    if (c->phase != Phase::event) return error(c, "fmi2NewDiscreteStates: only in event mode");
    // No discrete state: an event (the ground plane crossed) changes no value, only the law ahead.
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = fmi2False;
    info->nextEventTime = 0.0;
    return fmi2OK;
  });
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component comp) {
  return transition(comp, "fmi2EnterContinuousTimeMode", {Phase::event}, Phase::continuous);
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component comp, fmi2Boolean, fmi2Boolean* enter_event,
                                       fmi2Boolean* terminate) {
  return guarded(comp, "fmi2CompletedIntegratorStep", [&](Component* c) {
    *enter_event = fmi2False;
    *terminate = fmi2False;
    // simulate()'s state check on the integrator's accepted state (finite, off the singularity).
    if (std::string bad = c->in.state_problem(c->measure, c->in.t); !bad.empty()) {
      *terminate = fmi2True;
      return error(c, "fmi2CompletedIntegratorStep: " + bad, true);
    }
    c->measure = quadcopter::detail::singularity_measure_of(c->in.model(), c->in.x);
    return fmi2OK;
  });
}

fmi2Status fmi2SetTime(fmi2Component comp, fmi2Real time) {
  return guarded(comp, "fmi2SetTime", [&](Component* c) {
    if (!std::isfinite(time)) return error(c, "fmi2SetTime: the time must be finite");
    c->in.t = time;
    return fmi2OK;
  });
}

fmi2Status fmi2SetContinuousStates(fmi2Component comp, const fmi2Real x[], size_t nx) {
  return guarded(comp, "fmi2SetContinuousStates", [&](Component* c) {
    if (nx != static_cast<size_t>(qcfmu::kStates)) return error(c, "fmi2SetContinuousStates: wrong number of states");
    for (size_t i = 0; i < nx; ++i)
      if (!std::isfinite(x[i])) return error(c, "fmi2SetContinuousStates: a state is not finite");
    for (size_t i = 0; i < nx; ++i) c->in.x[static_cast<Eigen::Index>(i)] = x[i];
    return fmi2OK;
  });
}

fmi2Status fmi2GetDerivatives(fmi2Component comp, fmi2Real dx[], size_t nx) {
  return guarded(comp, "fmi2GetDerivatives", [&](Component* c) {
    if (nx != static_cast<size_t>(qcfmu::kStates)) return error(c, "fmi2GetDerivatives: wrong number of states");
    if (std::string bad = c->in.input_problem(); !bad.empty()) return error(c, "fmi2GetDerivatives: " + bad);
    const qcfmu::State d = c->in.derivative();
    for (size_t i = 0; i < nx; ++i) dx[i] = d[static_cast<Eigen::Index>(i)];
    return fmi2OK;
  });
}

fmi2Status fmi2GetEventIndicators(fmi2Component comp, fmi2Real z[], size_t nz) {
  return guarded(comp, "fmi2GetEventIndicators", [&](Component* c) {
    if (nz != 1) return error(c, "fmi2GetEventIndicators: the FMU has one event indicator");
    z[0] = c->in.x[quadcopter::idx::z] - c->in.p.ground_z;  // the centre of mass's height above the ground plane
    return fmi2OK;
  });
}

fmi2Status fmi2GetContinuousStates(fmi2Component comp, fmi2Real x[], size_t nx) {
  return guarded(comp, "fmi2GetContinuousStates", [&](Component* c) {
    if (nx != static_cast<size_t>(qcfmu::kStates)) return error(c, "fmi2GetContinuousStates: wrong number of states");
    for (size_t i = 0; i < nx; ++i) x[i] = c->in.x[static_cast<Eigen::Index>(i)];
    return fmi2OK;
  });
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component comp, fmi2Real x[], size_t nx) {
  return guarded(comp, "fmi2GetNominalsOfContinuousStates", [&](Component*) {
    for (size_t i = 0; i < nx; ++i) x[i] = 1.0;
    return fmi2OK;
  });
}

// --- Co-simulation -----------------------------------------------------------------------------

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                       const fmi2Real[]) {
  return unsupported(c, "fmi2SetRealInputDerivatives");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                        fmi2Real[]) {
  return unsupported(c, "fmi2GetRealOutputDerivatives");
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real h, fmi2Boolean) {
  return guarded(comp, "fmi2DoStep", [&](Component* c) {
    if (c->phase != Phase::stepping) return error(c, "fmi2DoStep: not in step mode (or a previous step failed)");
    if (!(std::isfinite(h) && h >= 0.0)) return error(c, "fmi2DoStep: the communication step must be finite, >= 0");
    const double tol = 1e-9 * std::max(1.0, std::abs(t));
    if (!(std::abs(t - c->in.t) <= tol)) {
      std::ostringstream os;
      os << "fmi2DoStep: currentCommunicationPoint " << t << " s is not the FMU's time " << c->in.t << " s";
      return error(c, os.str());
    }
    c->in.t = t;
    if (h == 0.0) return fmi2OK;
    if (std::string bad = c->in.advance(h); !bad.empty()) return error(c, "fmi2DoStep: " + bad, true);
    return fmi2OK;
  });
}

fmi2Status fmi2CancelStep(fmi2Component c) { return unsupported(c, "fmi2CancelStep"); }

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status*) { return unsupported(c, "fmi2GetStatus"); }

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind kind, fmi2Real* value) {
  return one_status(comp, "fmi2GetRealStatus", kind, fmi2LastSuccessfulTime, value, [](Component* c) { return c->in.t; });
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
  return unsupported(c, "fmi2GetIntegerStatus");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind kind, fmi2Boolean* value) {
  return one_status(comp, "fmi2GetBooleanStatus", kind, fmi2Terminated, value,
                    [](Component* c) { return c->phase == Phase::failed ? fmi2True : fmi2False; });
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
  return unsupported(c, "fmi2GetStringStatus");
}

}  // extern "C"
