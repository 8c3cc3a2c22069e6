// The planner's cost terms on the node variables (sets "x" and "xd"), weights from planner.yaml.
// All are quadratic in the variables: each gives its exact (constant) Hessian. One class per
// file in costs/.
#pragma once

#include "walkex/plan/costs/base_height_over_map.hpp"
#include "walkex/plan/costs/base_hold.hpp"
#include "walkex/plan/costs/rate_effort.hpp"
#include "walkex/plan/costs/smoothness.hpp"
#include "walkex/plan/costs/terminal_posture.hpp"
#include "walkex/plan/costs/wheel_speed_difference.hpp"
