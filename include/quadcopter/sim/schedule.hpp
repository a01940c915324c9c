#pragma once
// Piecewise-constant rotor-speed schedule: speeds.row(i) applies on [times[i], times[i+1]).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "../state.hpp"

namespace quadcopter {

template <class Scalar>
class Schedule {
 public:
  using Input = RotorSpeeds<Scalar>;
  using Table = Eigen::Matrix<Scalar, Eigen::Dynamic, 4, Eigen::RowMajor>;

  /// times strictly increasing and finite, times[0] = start; speeds (n x 4) finite and >= 0.
  Schedule(std::vector<Scalar> times, Table speeds) : times_(std::move(times)), speeds_(std::move(speeds)) {
    if (times_.empty()) throw std::invalid_argument("Schedule: needs at least one breakpoint");
    if (static_cast<Eigen::Index>(times_.size()) != speeds_.rows()) {
      std::ostringstream os;
      os << "Schedule: " << times_.size() << " breakpoint times but " << speeds_.rows()
         << " rows of rotor speeds; they must match";
      throw std::invalid_argument(os.str());
    }
    for (std::size_t i = 0; i < times_.size(); ++i) {
      if (!std::isfinite(static_cast<double>(times_[i])))
        throw std::invalid_argument("Schedule: breakpoint times must be finite");
      if (i > 0 && !(times_[i] > times_[i - 1]))
        throw std::invalid_argument("Schedule: breakpoint times must be strictly increasing");
    }
    if (!speeds_.allFinite() || (speeds_.array() < Scalar(0)).any())
      throw std::invalid_argument("Schedule: rotor speeds must be finite and >= 0");
  }

  /// Speeds in force at time t (the first row before times[0]).
  Input operator()(const Scalar& t) const noexcept {
    const auto it = std::upper_bound(times_.begin(), times_.end(), t);
    const auto i = it == times_.begin() ? 0 : static_cast<Eigen::Index>(it - times_.begin() - 1);
    return speeds_.row(i).transpose();
  }
  template <class State>
  Input operator()(const Scalar& t, const State&) const noexcept { return (*this)(t); }

  const std::vector<Scalar>& times() const noexcept { return times_; }
  const Table& speeds() const noexcept { return speeds_; }

 private:
  std::vector<Scalar> times_;
  Table speeds_;
};

}  // namespace quadcopter
