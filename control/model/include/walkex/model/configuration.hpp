// Operations on generalised coordinates q (n_q = 7 + n_j) and velocities u (n_u = 6 + n_j):
// integration on the manifold, difference, and sampling within limits.
#pragma once

#include <random>

#include <Eigen/Core>

#include "walkex/model/model.hpp"

namespace walkex::model {

/// q_out = q ⊞ u·dt: r += v·dt, quaternion ⊗ Exp(ω_B·dt), joints += q̇·dt (mimic-free).
void integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& u, double dt,
               Eigen::Ref<Eigen::VectorXd> q_out);
/// du = q1 ⊟ q0 (n_u): r1 − r0, Log(R0ᵀR1) in B, joint differences. integrate(q0, du, 1) = q1.
void difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                const Eigen::Ref<const Eigen::VectorXd>& q1, Eigen::Ref<Eigen::VectorXd> du);
/// Uniform joint positions within limits (continuous joints in [−π, π]), a random unit
/// quaternion and a base position in a ±1 m box. For tests and sampling.
Eigen::VectorXd randomConfiguration(const Model& model, std::mt19937& rng);

}  // namespace walkex::model
