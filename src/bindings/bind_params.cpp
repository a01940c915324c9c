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
  os << "layout : {\"+\", \"x\"}, optional\n    Rotor layout preset (sets r1x..r4z and s1..s4; default \"+\").\n"
        "rotor_positions : array_like (4, 3), optional\n    Hub positions [m] (stored in arm lengths of l).\n"
        "rotor_spins : array_like (4,), optional\n    Spin directions, +1 or -1 each.\n"
        "inertia : array_like (3, 3), optional\n    Symmetric inertia tensor [kg m^2] (Ixx..Izz, Ixy, Ixz, Iyz).\n"
        "c_D : array_like (3,), optional\n    Parasitic drag coefficients (c_Dx, c_Dy, c_Dz) [N s^2/m^2].\n"
        "wind : array_like (3,), optional\n    Constant wind in the world frame [m/s] (wind_x, wind_y, wind_z).\n"
        "    The groups are keywords of Params(...) and replace(...); single fields given as well are applied\n"
        "    after them.\n";
  os << "\nAttributes\n----------\nFIELDS : tuple of str\n    The field names in order (the columns of a "
        "parameter table).\n\nRaises\n------\nValueError\n    If a value is not physical (checked on "
        "construction, on assignment of a field, and by ``validate()``).\n";
  return os.str();
}

// ---- Array views of groups of fields (the layout, the inertia tensor, c_D, the wind): read as
// NumPy arrays, set through Params(**groups) / replace(**groups). The fields stay the one storage.

/// Hub positions [m], 4 x 3 (rotor i in row i): l (rx, ry, rz).
Eigen::Matrix<double, 4, 3, Eigen::RowMajor> rotor_positions_of(const Params& p) {
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> P;
  for (int i = 0; i < 4; ++i) P.row(i) = quadcopter::rotor_position(p, i).transpose();
  return P;
}
Eigen::Matrix<double, 3, 3, Eigen::RowMajor> inertia_of(const Params& p) {
  return quadcopter::params_detail::inertia_values(p);
}

/// The group keywords Params(...) and replace(...) accept besides the fields, in the order they apply.
constexpr const char* kGroups[] = {"layout", "rotor_positions", "rotor_spins", "inertia", "c_D", "wind"};

/// True when group keyword `g` sets field `f` (rotor_positions: r1x..r4z; rotor_spins: s1..s4; layout:
/// both; inertia: Ixx..Iyz; c_D: c_Dx..; wind: wind_x..).
bool group_sets(const std::string& g, const std::string& f) {
  const bool position = f.size() == 3 && f[0] == 'r' && f[1] >= '1' && f[1] <= '4';
  const bool spin = f.size() == 2 && f[0] == 's' && f[1] >= '1' && f[1] <= '4';
  if (g == "layout") return position || spin || f == "rotor_positions" || f == "rotor_spins";
  if (g == "rotor_positions") return position;
  if (g == "rotor_spins") return spin;
  if (g == "inertia") return f.size() == 3 && f[0] == 'I' && f != "I_M";
  if (g == "c_D") return f.rfind("c_D", 0) == 0 && f != "c_D";
  if (g == "wind") return f.rfind("wind_", 0) == 0;
  return false;
}

/// Applies the group keywords of kw to p; returns how many keywords it used. A group given with a
/// field (or another group) it sets is ambiguous: TypeError.
std::size_t apply_groups(Params& p, const py::kwargs& kw) {
  for (const char* g : kGroups) {
    if (!kw.contains(g)) continue;
    for (const auto& item : kw) {
      const std::string k = item.first.cast<std::string>();
      if (group_sets(g, k))
        throw py::type_error(std::string("Params: ") + g + " and " + k + " set the same fields; give one of them");
    }
  }
  std::size_t used = 0;
  if (kw.contains("layout")) {
    if (!py::isinstance<py::str>(kw["layout"]))
      throw py::type_error("Params: layout must be \"+\" or \"x\" (a string)");
    quadcopter::set_layout(p, quadcopter::rotor_layout_from_string(kw["layout"].cast<std::string>()));
    ++used;
  }
  // l first, so that rotor_positions [m] are stored in arm lengths of the new l.
  if (kw.contains("l")) p.l = real_number(kw["l"], "l");
  if (kw.contains("rotor_positions")) {
    const Eigen::Matrix<double, 4, 3> P = to_vector_matrix<4, 3>(kw["rotor_positions"], "rotor_positions");
    for (std::size_t i = 0; i < 4; ++i) {
      const auto r = static_cast<Eigen::Index>(i);
      p.rx[i] = P(r, 0) / p.l;
      p.ry[i] = P(r, 1) / p.l;
      p.rz[i] = P(r, 2) / p.l;
    }
    ++used;
  }
  if (kw.contains("rotor_spins")) {
    const Eigen::Vector4d sp = to_vector<4>(kw["rotor_spins"], "rotor_spins");
    for (std::size_t i = 0; i < 4; ++i) p.spin[i] = sp[static_cast<Eigen::Index>(i)];
    ++used;
  }
  if (kw.contains("inertia")) {
    const Eigen::Matrix3d I = to_vector_matrix<3, 3>(kw["inertia"], "inertia");
    if (!((I - I.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * I.cwiseAbs().maxCoeff()))
      throw py::value_error("Params: inertia must be a symmetric 3 x 3 matrix (the body-frame inertia tensor)");
    p.Ixx = I(0, 0), p.Iyy = I(1, 1), p.Izz = I(2, 2), p.Ixy = I(0, 1), p.Ixz = I(0, 2), p.Iyz = I(1, 2);
    ++used;
  }
  if (kw.contains("c_D")) {
    const Eigen::Vector3d c = to_vector<3>(kw["c_D"], "c_D");
    p.c_Dx = c[0], p.c_Dy = c[1], p.c_Dz = c[2];
    ++used;
  }
  if (kw.contains("wind")) {
    const Eigen::Vector3d w = to_vector<3>(kw["wind"], "wind");
    p.wind_x = w[0], p.wind_y = w[1], p.wind_z = w[2];
    ++used;
  }
  return used;
}

/// p with the fields and groups of kw changed (fields after groups), validated; TypeError naming
/// an unknown keyword.
Params replaced(const Params& p, const py::kwargs& kw) {
  Params out = p;
  std::size_t used = apply_groups(out, kw);
  for (std::size_t i = 0; i < kParamCount; ++i)
    if (kw.contains(kParamInfos[i].name)) {
      if (std::string(kParamInfos[i].name) != "l") param_at(out, i) = real_number(kw[kParamInfos[i].name], kParamInfos[i].name);
      ++used;
    }
  if (used != kw.size()) {
    std::string unknown;
    for (const auto& item : kw) {
      const std::string k = item.first.cast<std::string>();
      bool known = false;
      for (const ParamInfo& f : kParamInfos) known = known || k == f.name;
      for (const char* g : kGroups) known = known || k == g;
      if (!known) unknown += (unknown.empty() ? "" : ", ") + k;
    }
    throw py::type_error("Params: unknown keyword " + unknown + "; the fields are " +
                         std::string(py::str(py::type::of<Params>().attr("FIELDS"))) + " and the groups " +
                         "layout, rotor_positions, rotor_spins, inertia, c_D, wind");
  }
  out.validate();
  return out;
}

/// The array properties, on Params and FrozenParams alike.
template <class Class>
void def_group_properties(Class& c) {
  using P = typename Class::type;
  c.def_property_readonly(
       "rotor_positions", [](const P& p) { return to_numpy(rotor_positions_of(p)); },
       "Rotor hub positions in the body frame [m], shape (4, 3): l (r<i>x, r<i>y, r<i>z).")
      .def_property_readonly(
          "rotor_spins",
          [](const P& p) { return to_numpy(Eigen::Vector4d(p.spin[0], p.spin[1], p.spin[2], p.spin[3])); },
          "Spin of each rotor about +z_B, shape (4,): +1 counter-clockwise seen from above, -1 clockwise.")
      .def_property_readonly(
          "inertia", [](const P& p) { return to_numpy(inertia_of(p)); },
          "The body-frame inertia tensor [kg m^2], shape (3, 3).")
      .def_property_readonly(
          "c_D", [](const P& p) { return to_numpy(Eigen::Vector3d(p.c_Dx, p.c_Dy, p.c_Dz)); },
          "Parasitic drag coefficients along x_B, y_B, z_B [N s^2/m^2], shape (3,).")
      .def_property_readonly(
          "wind", [](const P& p) { return to_numpy(Eigen::Vector3d(p.wind_x, p.wind_y, p.wind_z)); },
          "Constant wind velocity in the world frame [m/s], shape (3,).");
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
  // Params(layout="x", rotor_positions=..., inertia=..., c_D=..., wind=..., **fields): the groups.
  c.def(py::init([](const py::kwargs& kw) { return replaced(Params{}, kw); }),
        "Params from fields and the group keywords layout (\"+\" or \"x\"), rotor_positions ((4, 3) [m], "
        "stored in arm lengths of l), rotor_spins ((4,)), inertia ((3, 3), symmetric), c_D ((3,)) and wind ((3,)).");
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
  c.attr("LAYOUTS") = py::make_tuple("+", "x");
  def_group_properties(c);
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
      .def("replace", &replaced,
           "A new (editable) Params with the given fields and groups (layout, rotor_positions, rotor_spins, "
           "inertia, c_D, wind) changed, validated: ``model.params.replace(m=0.5, layout=\"x\")``.")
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
