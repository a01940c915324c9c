// quadcopter.Params: every part of the class (constructor keywords and defaults, properties,
// docstring, repr, equality, pickling, FIELDS) is generated from the one field list,
// quadcopter::for_each_param (include/quadcopter/params.hpp). A new field needs no change here.
#include <array>
#include <cstddef>
#include <utility>

#include "bind_params.hpp"

namespace qcb {
namespace {

using quadcopter::kParamCount;
using quadcopter::kParamInfos;
using quadcopter::param_at;
using quadcopter::ParamInfo;

template <std::size_t>
using Double = double;

/// Params(*, m=..., g=..., ...): keyword-only, one keyword per field, validated.
template <std::size_t... I>
void def_init(py::class_<Params>& c, std::index_sequence<I...>) {
  const Params d;
  c.def(py::init([](Double<I>... v) {
          Params p;
          ((param_at(p, I) = v), ...);
          p.validate();
          return p;
        }),
        py::kw_only(), py::arg(kParamInfos[I].name) = param_at(d, I)...);
}

std::string class_doc() {
  std::ostringstream os;
  os << "Physical parameters of the quadrotor (SI units). Defaults are Luukkonen (2011), Table 1.\n\n"
        "Parameters\n----------\n";
  for (const ParamInfo& f : kParamInfos) os << f.name << " : float\n    " << f.doc << " [" << f.unit << "]\n";
  os << "\nAttributes\n----------\nFIELDS : tuple of str\n    The field names in order (the columns of a "
        "parameter table).\n\nRaises\n------\nValueError\n    If a value is not physical (checked on "
        "construction, on assignment of a field, and by ``validate()``).\n";
  return os.str();
}

py::tuple values_of(const Params& p) {
  py::tuple t(kParamCount);
  for (std::size_t i = 0; i < kParamCount; ++i) t[i] = param_at(p, i);
  return t;
}

}  // namespace

py::object frozen_params(const Params& p) { return py::cast(FrozenParams{p}); }

void bind_params(py::module_& m) {
  static const std::string doc = class_doc();
  py::class_<Params> c(m, "Params", doc.c_str());
  def_init(c, std::make_index_sequence<kParamCount>{});
  py::tuple names(kParamCount);
  for (std::size_t i = 0; i < kParamCount; ++i) {
    const ParamInfo& f = kParamInfos[i];
    names[i] = f.name;
    static std::array<std::string, kParamCount> docs;
    docs[i] = std::string(f.doc) + " [" + f.unit + "]";
    c.def_property(
        f.name, [i](const Params& p) { return param_at(p, i); },
        [i](Params& p, double v) {
          quadcopter::check_param(kParamInfos[i], v);  // one field's rule; validate() checks the rest
          param_at(p, i) = v;
        },
        docs[i].c_str());
  }
  c.attr("FIELDS") = names;
  c.def("validate", &Params::validate, "Raise ValueError naming the first non-physical field.")
      .def("values", &values_of, "The field values in the order of FIELDS (a row of a parameter table).")
      .def(
          "to_dict",
          [](const Params& p) {
            py::dict o;
            for (std::size_t i = 0; i < kParamCount; ++i) o[kParamInfos[i].name] = param_at(p, i);
            return o;
          },
          "All fields as a dict (name -> value in SI units); ``Params(**d)`` rebuilds it.")
      .def("__copy__", [](const Params& p) { return p; })
      .def("__deepcopy__", [](const Params& p, const py::dict&) { return p; }, py::arg("memo"))
      .def(py::pickle([](const Params& p) { return values_of(p); },
                      [](const py::tuple& t) {
                        if (t.size() != kParamCount)
                          throw py::value_error("Params: bad pickle state (" + std::to_string(t.size()) +
                                                " values, expected " + std::to_string(kParamCount) + ")");
                        Params p;
                        for (std::size_t i = 0; i < kParamCount; ++i) param_at(p, i) = t[i].cast<double>();
                        p.validate();
                        return p;
                      }))
      .def("__eq__", [](const Params& a, const Params& b) { return a == b; }, py::arg("other"), py::is_operator())
      .def(
          "replace",
          [](const Params& p, const py::kwargs& kw) {
            Params out = p;
            std::size_t used = 0;
            for (std::size_t i = 0; i < kParamCount; ++i)
              if (kw.contains(kParamInfos[i].name)) {
                param_at(out, i) = kw[kParamInfos[i].name].cast<double>();
                ++used;
              }
            if (used != kw.size())
              throw py::type_error("Params.replace: unknown field; the fields are " +
                                   std::string(py::str(py::type::of<Params>().attr("FIELDS"))));
            out.validate();
            return out;
          },
          "A new (editable) Params with the given fields changed, validated: ``model.params.replace(m=0.5)``.")
      .def("__repr__", [](const Params& p) {
        std::ostringstream os;
        os.precision(6);
        os << "Params(";
        for (std::size_t i = 0; i < kParamCount; ++i)
          os << (i ? ", " : "") << kParamInfos[i].name << "=" << param_at(p, i);
        os << ")";
        return os.str();
      });

  // The Params a model, controller or scenario reports: read-only, so that
  // `model.params.m = 0.5` raises instead of silently editing a copy.
  py::class_<FrozenParams, Params> frozen(m, "FrozenParams", R"doc(
Read-only Params, as reported by a model or controller (``model.params``): the parameters of an
existing model cannot change. Assigning a field raises AttributeError; ``replace(**fields)`` gives
an editable copy to build a new model from.
)doc");
  for (std::size_t i = 0; i < kParamCount; ++i)
    frozen.def_property(
        kParamInfos[i].name, [i](const FrozenParams& p) { return param_at(static_cast<const Params&>(p), i); },
        [i](FrozenParams&, double) {
          throw py::attribute_error(std::string("Params.") + kParamInfos[i].name +
                                    " of a model or controller is read-only; build a new one from "
                                    "params.replace(" + kParamInfos[i].name + "=...)");
        });
  frozen.def(py::pickle([](const FrozenParams& p) { return values_of(p); },
                        [](const py::tuple& t) {
                          if (t.size() != kParamCount) throw py::value_error("FrozenParams: bad pickle state");
                          FrozenParams p;
                          for (std::size_t i = 0; i < kParamCount; ++i)
                            param_at(static_cast<Params&>(p), i) = t[i].cast<double>();
                          p.validate();
                          return p;
                        }));
}

}  // namespace qcb
