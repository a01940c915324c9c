// The batched kernels' dispatch (the rollout call itself is decoded in bind_rollout.cpp).
//
// Runtime dispatch (batch_kernels.hpp): the kernels run at the widest x86-64 level this CPU supports
// (batch/isa.hpp), lowered by QUADCOPTER_BATCH_ISA, chosen at import; set_batch_isa() changes it. The
// baseline kernels are part of this module; a wider level's are in _batch_<level>.so next to it,
// opened (RTLD_LOCAL) only when the CPU runs that level.
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#if defined(__linux__) || defined(__APPLE__)
#include <dlfcn.h>
#include <unistd.h>
#define QUADCOPTER_HAS_DLOPEN 1
#endif

#include "batch_kernels.hpp"
#include "common.hpp"

namespace qcb {
namespace {

namespace qb = quadcopter::batch;

/// The kernel table of every level (null where unavailable, with the reason) and the current one.
struct Dispatch {
  const BatchKernels* table[3] = {nullptr, nullptr, nullptr};
  std::string why_not[3];
  qb::Isa current = qb::Isa::baseline;
  /// The current level's table; RuntimeError in a build without the baseline kernels whose wide
  /// objects did not load (nothing to run on).
  const BatchKernels& kernels() const {
    const int i = static_cast<int>(current);
    if (!table[i]) throw std::runtime_error("the batched kernels are not available: " + why_not[i]);
    return *table[i];
  }
};

Dispatch& dispatch() {
  static Dispatch d;
  return d;
}

int dispatch_anchor = 0;  // an address inside this module, for dladdr

/// Opens _batch_<level>.so from this module's directory; the reason in `why` when it cannot.
const BatchKernels* load_level(qb::Isa isa, std::string& why) {
#ifdef QUADCOPTER_HAS_DLOPEN
  Dl_info info{};
  if (!dladdr(&dispatch_anchor, &info) || !info.dli_fname) {
    why = "cannot locate the module's directory (dladdr)";
    return nullptr;
  }
  std::string dir = info.dli_fname;
  const std::size_t slash = dir.find_last_of('/');
  dir = slash == std::string::npos ? std::string(".") : dir.substr(0, slash);
  const std::string name = qb::isa_name(isa);
  const std::string path = dir + "/_batch_" + name + ".so";
  if (access(path.c_str(), F_OK) != 0) {
    why = "this build has no " + name + " kernels (" + path +
          " is absent: a source build with QUADCOPTER_KERNEL_LEVELS=host has only the levels of the CPU it was "
          "built on)";
    return nullptr;
  }
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* err = dlerror();
    why = "cannot open " + path + ": " + (err ? err : "?");
    return nullptr;
  }
  using Entry = const BatchKernels* (*)() noexcept;
  const std::string symbol = "quadcopter_batch_kernels_" + name;
  void* sym = dlsym(handle, symbol.c_str());
  if (!sym) {
    why = path + " has no " + symbol;
    return nullptr;
  }
  Entry entry;
  static_assert(sizeof(entry) == sizeof(sym));
  std::memcpy(&entry, &sym, sizeof(entry));
  const BatchKernels* t = entry();
  if (t->isa != isa) {
    why = path + " holds kernels for another level";
    return nullptr;
  }
  if (t->layout != interface_layout()) {
    why = path + " was built with another layout of the interface types";
    return nullptr;
  }
  return t;  // the handle stays open for the life of the process
#else
  (void)isa;
  why = "this platform has no dlopen";
  return nullptr;
#endif
}

/// At import: every level the CPU runs and whose kernels load, then the choice (QUADCOPTER_BATCH_ISA).
void init_dispatch() {
  Dispatch& d = dispatch();
#ifdef QUADCOPTER_NO_BASELINE_KERNELS
  d.why_not[0] = "this build has no baseline kernels (a source build with QUADCOPTER_KERNEL_LEVELS=host compiles "
                 "only the wider levels of a CPU that has them; QUADCOPTER_KERNEL_LEVELS=all for every level)";
#else
  d.table[0] = quadcopter_batch_kernels_baseline();
#endif
  qb::Isa best = qb::Isa::baseline;
  for (qb::Isa isa : {qb::Isa::avx2, qb::Isa::avx512}) {
    const int i = static_cast<int>(isa);
    if (!qb::cpu_supports(isa)) {
      d.why_not[i] = std::string("this CPU does not run ") + qb::isa_name(isa);
      continue;
    }
#ifdef QUADCOPTER_BATCH_DISPATCH
    d.table[i] = load_level(isa, d.why_not[i]);
#else
    d.why_not[i] = "the module was built without the per-level kernels";
#endif
    if (d.table[i]) best = isa;
  }
  std::string warning;
  d.current = qb::select_isa(best, std::getenv(qb::kIsaEnvVar), &warning);
  // A requested level below `best` whose object did not load (avx2 missing, avx512 present): the
  // next lower level that did, else (a build without the baseline's) the next higher one.
  const qb::Isa requested = d.current;
  const bool available[3] = {d.table[0] != nullptr, d.table[1] != nullptr, d.table[2] != nullptr};
  d.current = qb::nearest_available(requested, available);
  if (d.current != requested && warning.empty())
    warning = std::string(qb::kIsaEnvVar) + "='" + qb::isa_name(requested) + "': " +
              d.why_not[static_cast<int>(requested)] + "; using " + qb::isa_name(d.current);
  if (!warning.empty() && PyErr_WarnEx(PyExc_RuntimeWarning, warning.c_str(), 1) != 0) throw py::error_already_set();
}

std::vector<std::string> available_levels() {
  std::vector<std::string> out;
  for (qb::Isa isa : qb::kIsaLevels)
    if (dispatch().table[static_cast<int>(isa)]) out.emplace_back(qb::isa_name(isa));
  return out;
}

template <class T>
py::tuple sincos_impl(const py::array& x_obj) {
  using Arr = py::array_t<T, py::array::c_style | py::array::forcecast>;
  const Arr x = Arr::ensure(x_obj);
  py::array_t<T> s(x.size()), c(x.size());
  const BatchKernels& k = dispatch().kernels();
  SincosFn<T> f;
  if constexpr (sizeof(T) == 4)
    f = k.sincos_float;
  else
    f = k.sincos_double;
  f(x.data(), s.mutable_data(), c.mutable_data(), static_cast<std::int64_t>(x.size()));
  return py::make_tuple(s, c);
}
}  // namespace

const BatchKernels& current_kernels() { return dispatch().kernels(); }

void bind_batch(py::module_& m) {
  init_dispatch();
  // A rollout's per-drone status codes and what each means (batch/problem.hpp: DroneStatus).
  py::dict status;
  for (const qb::DroneStatus s : {qb::DroneStatus::ok, qb::DroneStatus::non_finite, qb::DroneStatus::singular})
    status[py::int_(static_cast<int>(s))] = qb::to_string(s);
  m.attr("_DRONE_STATUS_NAMES") = status;
  m.def(
      "batch_isa", [] { return std::string(qb::isa_name(dispatch().current)); },
      "The x86-64 level the batched kernels (``rollout``) run at: 'baseline' (SSE2), 'avx2' (AVX2 + FMA) or\n"
      "'avx512' (AVX-512 F/DQ/VL). At import: the widest this CPU runs, lowered by the environment variable\n"
      "QUADCOPTER_BATCH_ISA; ``set_batch_isa`` changes it.");
  m.def("batch_isa_levels", &available_levels,
        "The levels ``set_batch_isa`` accepts here, narrowest first: those this CPU runs and this build has.");
  m.def(
      "set_batch_isa",
      [](const std::string& level) {
        qb::Isa isa;
        if (!qb::parse_isa(level.c_str(), isa))
          throw py::value_error("level must be 'baseline', 'avx2' or 'avx512', got '" + level + "'");
        Dispatch& d = dispatch();
        if (!d.table[static_cast<int>(isa)])
          throw py::value_error("level '" + level + "' is not available: " + d.why_not[static_cast<int>(isa)]);
        const std::string previous = qb::isa_name(d.current);
        d.current = isa;
        return previous;
      },
      py::arg("level"),
      "Runs the batched kernels at ``level`` from now on (every thread); returns the previous level.\n"
      "ValueError when this CPU or build does not have it (``batch_isa_levels``). Every level gives the same\n"
      "results, bit for bit (no FMA contraction), for any thread count.");
  m.def(
      "batch_lanes",
      [](const py::object& dtype) {
        const py::dtype dt = py::dtype::from_args(dtype);
        if (dt.is(py::dtype::of<float>())) return dispatch().kernels().lanes_float;
        if (dt.is(py::dtype::of<double>())) return dispatch().kernels().lanes_double;
        throw py::value_error("dtype must be float32 or float64, got " + std::string(py::str(dt)));
      },
      py::arg("dtype"), "Drones per lane vector at the current level for float32 or float64 (one register of the level).");
  m.def(
      "_batch_sincos",
      [](const py::array& x) {
        if (x.dtype().is(py::dtype::of<float>())) return sincos_impl<float>(x);
        return sincos_impl<double>(x);
      },
      py::arg("x"), "The batched kernels' vectorised sincos at the current level (tests): (sin x, cos x).");
  bind_rollout(m);  // _rollout (bind_rollout.cpp): after the dispatch it runs on
}

}  // namespace qcb
