// The legs' bodies and frames the constraint sets need.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "walkex/model/model.hpp"
#include "walkex/plan/collocation.hpp"

namespace walkex::plan {

/// The legs' bodies and frames the constraints need (LF, RF, LH, RH).
struct LegFrames {
  std::array<int, 4> hub_body{}, wheel_body{}, wheel_index{};  ///< wheel_index: the spin's x index
  std::array<Eigen::Vector3d, 4> hub_offset{};                 ///< hub point in its body
  std::array<Eigen::Vector3d, 4> wheel_axis{};                 ///< spin axis in the wheel body
  std::array<std::vector<int>, 4>
      columns;  ///< the coordinates a leg's wheel depends on: base and its leg
  explicit LegFrames(const model::Model& model);
};

/// The base's six coordinates and those of the joints on the way to `body`.
std::vector<int> supportColumns(const model::Model& model, int body);

}  // namespace walkex::plan
