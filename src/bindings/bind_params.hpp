#pragma once
// quadcopter.Params and its read-only form FrozenParams (bind_params.cpp).
#include "common.hpp"

namespace qcb {

/// Params as a model or controller reports them (`model.params`): fields cannot be assigned.
struct FrozenParams : Params {
  FrozenParams() = default;
  explicit FrozenParams(const Params& p) : Params(p) {}
};

/// A FrozenParams copy of p, as a Python object.
py::object frozen_params(const Params& p);

}  // namespace qcb
