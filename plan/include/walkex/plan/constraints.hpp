// The planner's physical constraints, one class per idea, each evaluated on the spline at every
// node and midpoint (SampleConstraint): stance wheels on the map, rolling without side slip with
// the wheel spinning at the rolling speed, the CoM inside the support polygon shrunk by a
// margin, the body clear of the ground, the shovel's speed limit, the arm kept off the body and
// the front legs; one class per file in constraints/. Limits on joints, rates, base roll and
// angular rate are variable bounds (src/formulation.cpp).
#pragma once

#include "walkex/plan/constraints/base_clearance.hpp"
#include "walkex/plan/constraints/body_clearance.hpp"
#include "walkex/plan/constraints/joint_limits_along.hpp"
#include "walkex/plan/constraints/leg_frames.hpp"
#include "walkex/plan/constraints/self_collision.hpp"
#include "walkex/plan/constraints/shovel_speed.hpp"
#include "walkex/plan/constraints/support_polygon.hpp"
#include "walkex/plan/constraints/wheel_contact.hpp"
#include "walkex/plan/constraints/wheel_rolling.hpp"
