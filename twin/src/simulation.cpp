// Building the btMultiBody from the model, and stepping it.
//
// Bullet simulates each link in a frame at its centre of mass along its principal axes, with a
// diagonal inertia. Each of our bodies (fixed links already merged) becomes one Bullet link whose
// frame is body frame · (V, com), V the eigenvectors of the body's inertia about its CoM.
//
// A mimic body is a free revolute link whose constraint q_mimic = scale·q_master + offset is
// enforced by projection in every step: the free velocities get the M-orthogonal projection onto
// J u = 0 (the ideal constraint impulse, with Bullet's own M⁻¹ from
// calcAccelerationDeltasMultiDof) before the positions are integrated, and the mimic position is
// then set exactly. That is the semi-implicit Euler step of the constrained dynamics. Bullet's
// btMultiBodyGearConstraint was tried first and measured: within one multibody it let PARALLEL
// drift 0.026–0.044 rad from −HFE in 0.1 s at 1 kHz (50 or 200 iterations alike).
//
// The joints' end stops are force elements too (EndStopOptions), not Bullet's joint-limit
// constraints: nothing here runs Bullet's constraint solver.
#include "walkex/twin/simulation.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "walkex/common/check.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/data.hpp"
#include "walkex/model/kinematics.hpp"

static_assert(sizeof(btScalar) == 8, "the twin runs Bullet in double precision (bullet-float64)");

namespace walkex::twin {
namespace {

btVector3 bt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btQuaternion btQuat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return {q.x(), q.y(), q.z(), q.w()};
}
Eigen::Matrix3d eigRot(const btQuaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
}

}  // namespace

struct Simulation::Impl {
  const model::Model& model;
  const terrain::Terrain& terrain;
  SimulationOptions options;
  double dt;
  double time = 0.0;

  std::unique_ptr<btMultiBody> mb;
  struct Mimic {
    int link, master_link;
    double scale, offset;
  };
  std::vector<Mimic> mimics;
  // Projection workspace (n_ext = 6 + dofs; one column of W = M⁻¹Jᵀ per mimic).
  std::vector<double> force, response, delta;
  Eigen::MatrixXd W, constraint_mass;  // W = M⁻¹Jᵀ and J W, sized once
  Eigen::VectorXd residual, lambda;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;

  struct EndStop {
    int joint, link;
    double lower, upper, stiffness, damping;
  };
  std::vector<EndStop> end_stops;
  Eigen::VectorXd end_stop_efforts;  // per independent joint, the last step's

  std::vector<Eigen::Matrix3d> V;          // per body: principal axes in the body frame
  std::vector<Eigen::Vector3d> diag;       // per body: principal moments
  Eigen::VectorXd efforts;                 // per independent joint
  std::array<int, kWheels> wheel_frame{};  // *_WHEEL_CENTER frames
  std::array<int, kWheels> wheel_body{};   // *_WHEEL bodies (spinning)
  std::array<WheelContact, kWheels> contacts{};
  std::array<WheelGeometry, kWheels> wheels{};  // the options' with each wheel's radius
  struct RigidBodyPoints {
    int body;
    std::vector<Eigen::Vector3d> points;  // in the body frame
  };
  std::vector<RigidBodyPoints> rigid;
  std::vector<RigidBodyPoints> clearance;  // every body off the legs
  int rigid_points_in_contact = 0;
  bool crashed = false;
  std::array<WheelSoilContact, kWheels> soil_contacts{};
  model::Data data;
  Eigen::VectorXd q, u;

  Impl(const model::Model& m, const terrain::Terrain& t, SimulationOptions o)
      : model(m),
        terrain(t),
        options(o),
        dt(1.0 / o.physics_rate),
        data(m),
        q(m.nominalConfiguration()),
        u(Eigen::VectorXd::Zero(m.nu())) {
    efforts = end_stop_efforts = Eigen::VectorXd::Zero(m.nJoints());
    principalFrames();
    build();
    buildEndStops();
    // The documented pitfall of mixed precision (headers double, library single) is garbage read
    // back from the library: getLinkMass is compiled into libBulletDynamics, not inlined.
    if (mb->getNumLinks() > 0 &&
        std::abs(mb->getLinkMass(0) - std::max(m.body(1).mass, 1e-6)) > 1e-9 * m.body(1).mass)
      throw std::runtime_error("Bullet precision mismatch: a link mass does not read back");
    for (const char* frame : {"BASE", "CABIN", "SHOVEL"})
      addRigidBody(m.frame(m.frameId(frame)).body);
    for (const model::Body& b : m.bodies()) {  // the body, cabin and arm: what must stay clear
      const int i = static_cast<int>(&b - m.bodies().data());
      if (b.mass > 0.0 && (b.joint < 0 || m.joint(b.joint).leg < 0))
        clearance.push_back(boxPoints(i));
    }
    const char* legs[kWheels] = {"LF", "RF", "LH", "RH"};
    for (int w = 0; w < kWheels; ++w) {
      wheel_frame[w] = m.frameId(std::string(legs[w]) + "_WHEEL_CENTER");
      wheel_body[w] = m.joint(m.jointId(std::string(legs[w]) + "_WHEEL")).body;
    }
    for (int w = 0; w < kWheels; ++w) {  // each its own radius: a worn or soft tyre
      wheels[w] = options.wheel;
      if (wheels[w].radius == 0.0) wheels[w].radius = m.wheelRadius(w);
      WALKEX_THROW_UNLESS(std::isfinite(wheels[w].radius) && wheels[w].radius > 0.0,
                          "wheel radius " + std::to_string(wheels[w].radius) + " m");
    }
    {  // from the model: spin inertia of the LF wheel / r²
      const model::Body& wb = m.body(wheel_body[0]);
      const double r = wheels[0].radius;
      options.contact.rim_mass =
          (wb.axis.dot(wb.inertia_com * wb.axis) + wb.mass * wb.com.cross(wb.axis).squaredNorm()) /
          (r * r);
    }
  }

  void buildEndStops() {
    const EndStopOptions& o = options.end_stops;
    if (!o.enabled) return;
    WALKEX_THROW_UNLESS(
        std::isfinite(o.omega) && o.omega > 0.0 && std::isfinite(o.zeta) && o.zeta >= 0.0,
        "end stops: omega " + std::to_string(o.omega) + " rad/s, zeta " + std::to_string(o.zeta));
    const Eigen::VectorXd lightest = model::lightestJointInertias(model);
    for (const model::Joint& j : model.joints()) {
      if (j.continuous) continue;  // no position limits
      const double inertia = lightest[j.index];
      end_stops.push_back({j.index, j.body - 1, j.limits.lower, j.limits.upper,
                           inertia * o.omega * o.omega, 2.0 * o.zeta * o.omega * inertia});
    }
  }

  /// Past a limit the stop pushes back, never pulls: a joint leaving its stop is free at once.
  void applyEndStops() {
    for (const EndStop& s : end_stops) {
      const double x = mb->getJointPos(s.link), xd = mb->getJointVel(s.link);
      double tau = 0.0;
      if (x > s.upper)
        tau = std::min(0.0, -s.stiffness * (x - s.upper) - s.damping * xd);
      else if (x < s.lower)
        tau = std::max(0.0, s.stiffness * (s.lower - x) - s.damping * xd);
      end_stop_efforts[s.joint] = tau;
      if (tau != 0.0) mb->addJointTorque(s.link, tau);
    }
  }

  /// Contact points of a body: corners, edge midpoints and face centres of its equivalent-inertia
  /// box (the box with the body's mass and principal moments), in the body frame.
  void addRigidBody(int body) {
    for (auto& existing : rigid)
      if (existing.body == body) return;  // a frame on an already listed body
    rigid.push_back(boxPoints(body));
  }

  RigidBodyPoints boxPoints(int body) const {
    const model::Body& b = model.body(body);
    const Eigen::Vector3d I = diag[body];
    const double m = std::max(b.mass, 1e-6);
    // Box: I_x = m(b² + c²)/12 … ⇒ a² = 6(I_y + I_z − I_x)/m.
    Eigen::Vector3d half;
    for (int k = 0; k < 3; ++k)
      half[k] = 0.5 * std::sqrt(std::max(0.0, 6.0 * (I.sum() - 2.0 * I[k]) / m));
    RigidBodyPoints rb{body, {}};
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z) {
          if (x == 0 && y == 0 && z == 0) continue;
          rb.points.push_back(b.com +
                              V[body] * Eigen::Vector3d(x * half.x(), y * half.y(), z * half.z()));
        }
    return rb;
  }

  void principalFrames() {
    for (const model::Body& b : model.bodies()) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(b.inertia_com);
      Eigen::Matrix3d R = es.eigenvectors();
      if (R.determinant() < 0) R.col(2) *= -1.0;
      V.push_back(R);
      diag.push_back(es.eigenvalues().cwiseMax(1e-9));
    }
  }

  void build() {
    const auto& bodies = model.bodies();
    const int links = model.nBodies() - 1;
    mb = std::make_unique<btMultiBody>(links, bodies[0].mass, bt(diag[0]), false, false);
    for (int i = 1; i < model.nBodies(); ++i) {
      const model::Body& b = bodies[i];
      const model::Body& p = bodies[b.parent];
      // At q = 0 the child body frame is the joint frame (R_pj, p_pj) in the parent body frame.
      const Eigen::Matrix3d R_child_parent = (b.R_parent_joint * V[i]).transpose() * V[b.parent];
      const Eigen::Vector3d pivot = V[b.parent].transpose() * (b.p_parent_joint - p.com);
      const Eigen::Vector3d to_com = V[i].transpose() * b.com;
      const Eigen::Vector3d axis = V[i].transpose() * b.axis;
      const double mass = std::max(b.mass, 1e-6);
      if (b.joint_type == model::JointType::kPrismatic) {
        mb->setupPrismatic(i - 1, mass, bt(diag[i]), b.parent - 1, btQuat(R_child_parent), bt(axis),
                           bt(pivot), bt(to_com), true);
      } else {
        mb->setupRevolute(i - 1, mass, bt(diag[i]), b.parent - 1, btQuat(R_child_parent), bt(axis),
                          bt(pivot), bt(to_com), true);
      }
    }
    mb->finalizeMultiDof();
    mb->setLinearDamping(0.0);
    mb->setAngularDamping(0.0);
    mb->setMaxCoordinateVelocity(1e3);
    mb->setUseGyroTerm(true);
    mb->setHasSelfCollision(false);
    mb->setCanSleep(false);
    for (int i = 1; i < model.nBodies(); ++i) {
      const model::Body& b = bodies[i];
      if (b.scale == 1.0 && b.offset == 0.0) continue;
      mimics.push_back({i - 1, model.joint(b.joint).body - 1, b.scale, b.offset});
    }
    const int n_ext = 6 + mb->getNumDofs();
    force.assign(n_ext, 0.0);
    response.assign(n_ext, 0.0);
    delta.assign(n_ext, 0.0);
    const auto nm = static_cast<Eigen::Index>(mimics.size());
    W = Eigen::MatrixXd::Zero(n_ext, nm);
    constraint_mass = Eigen::MatrixXd::Zero(nm, nm);
    residual = lambda = Eigen::VectorXd::Zero(nm);
    ldlt.compute(Eigen::MatrixXd::Identity(
        nm, nm));  // sized once (a copy of an uncomputed LDLT reads its uninitialised status)
  }

  /// Puts the state back on the mimic constraints (see the file comment).
  void projectMimics() {
    if (mimics.empty()) return;
    const int n_ext = 6 + mb->getNumDofs(), m = static_cast<int>(mimics.size());
    const auto dof = [&](int link) { return 6 + mb->getLink(link).m_dofOffset; };
    // W = M⁻¹Jᵀ, row k of J: +1 on the mimic, −scale on the master.
    for (int k = 0; k < m; ++k) {
      std::fill(force.begin(), force.end(), 0.0);
      force[dof(mimics[k].link)] = 1.0;
      force[dof(mimics[k].master_link)] = -mimics[k].scale;
      mb->calcAccelerationDeltasMultiDof(force.data(), response.data(), scratch_r, scratch_v);
      for (int i = 0; i < n_ext; ++i) W(i, k) = response[i];
    }
    Eigen::MatrixXd& A = constraint_mass;
    Eigen::VectorXd& r = residual;
    const btScalar* v = mb->getVelocityVector();
    for (int k = 0; k < m; ++k) {
      const int dk = dof(mimics[k].link), hk = dof(mimics[k].master_link);
      r[k] = v[dk] - mimics[k].scale * v[hk];
      for (int l = 0; l < m; ++l) A(k, l) = W(dk, l) - mimics[k].scale * W(hk, l);
    }
    ldlt.compute(A);
    lambda = ldlt.solve(r);
    for (int i = 0; i < n_ext; ++i) delta[i] = -W.row(i).dot(lambda);
    mb->applyDeltaVeeMultiDof(delta.data(), 1.0);
  }

  void push() {
    const auto& bodies = model.bodies();
    const Eigen::Quaterniond quat = model::baseQuaternion(q).normalized();
    const Eigen::Matrix3d R0 = quat.toRotationMatrix();
    const Eigen::Vector3d c0 = R0 * bodies[0].com;
    mb->setBasePos(bt(q.head<3>() + c0));
    mb->setWorldToBaseRot(btQuat(R0 * V[0]).inverse());
    const Eigen::Vector3d w = R0 * u.segment<3>(3);
    mb->setBaseOmega(bt(w));
    mb->setBaseVel(bt(u.head<3>() + w.cross(c0)));
    for (int i = 1; i < model.nBodies(); ++i) {
      const model::Body& b = bodies[i];
      mb->setJointPos(i - 1, b.scale * q[b.q_index] + b.offset);
      mb->setJointVel(i - 1, b.scale * u[b.u_index]);
    }
    btAlignedObjectArray<btQuaternion> world_to_local;
    btAlignedObjectArray<btVector3> local_origin;
    mb->forwardKinematics(world_to_local, local_origin);
  }

  void pull() {
    const auto& bodies = model.bodies();
    const Eigen::Matrix3d R0 = eigRot(mb->getWorldToBaseRot().inverse()) * V[0].transpose();
    const Eigen::Vector3d c0 = R0 * bodies[0].com;
    q.head<3>() = eig(mb->getBasePos()) - c0;
    q.segment<4>(3) = Eigen::Quaterniond(R0).coeffs();
    const Eigen::Vector3d w = eig(mb->getBaseOmega());
    u.head<3>() = eig(mb->getBaseVel()) - w.cross(c0);
    u.segment<3>(3) = R0.transpose() * w;
    for (const model::Joint& j : model.joints()) {
      q[j.q_index] = mb->getJointPos(j.body - 1);
      u[j.u_index] = mb->getJointVel(j.body - 1);
    }
  }

  void applyRigidContacts() {
    rigid_points_in_contact = 0;
    const Eigen::Vector3d O = data.p_world[0];
    for (const RigidBodyPoints& rb : rigid) {
      const int link = rb.body - 1;
      const Eigen::Vector3d com =
          rb.body == 0 ? eig(mb->getBasePos()) : eig(mb->localPosToWorld(link, btVector3(0, 0, 0)));
      for (const Eigen::Vector3d& local : rb.points) {
        const Eigen::Vector3d p = data.p_world[rb.body] + data.R_world[rb.body] * local;
        if (!terrain.truth.contains(p.x(), p.y())) continue;
        const double h = terrain.truth.height(p.x(), p.y());
        if (p.z() >= h) continue;
        const Eigen::Vector3d n = terrain.truth.normal(p.x(), p.y());
        const double depth = (h - p.z()) * n.z();
        const auto& twist = data.V[rb.body];
        const Eigen::Vector3d v = twist.head<3>() + twist.tail<3>().cross(p - O);
        const auto& ro = options.rigid;
        const double fn = std::max(0.0, ro.stiffness * depth - ro.damping * v.dot(n));
        const Eigen::Vector3d vt = v - v.dot(n) * n;
        const double mu = terrain.soil.at(p.x(), p.y()).friction;
        Eigen::Vector3d f = fn * n;
        if (vt.norm() > 1e-12)
          f -= mu * fn * std::tanh(vt.norm() / ro.slip_velocity) * vt.normalized();
        if (rb.body == 0) {
          mb->addBaseForce(bt(f));
          mb->addBaseTorque(bt((p - com).cross(f)));
        } else {
          mb->addLinkForce(link, bt(f));
          mb->addLinkTorque(link, bt((p - com).cross(f)));
        }
        ++rigid_points_in_contact;
      }
    }
    crashed |= rigid_points_in_contact > 0;
  }

  void applyWheelForces() {
    model::forwardKinematics(model, data, q, u);
    for (int w = 0; w < kWheels; ++w) {
      const int f = wheel_frame[w];
      WheelState s;
      s.center = data.p_frame[f];
      s.axis = data.R_frame[f].col(1);
      s.velocity =
          model::frameVelocity(model, data, f, model::ReferenceFrame::kWorldAligned).head<3>();
      s.spin = u[model.body(wheel_body[w]).u_index];
      const Eigen::Vector2d xy = s.center.head<2>();
      contacts[w] = soil_contacts[w].update(wheels[w], s, terrain.truth,
                                            terrain.soil.at(xy.x(), xy.y()), options.contact, dt);
      if (!contacts[w].in_contact) continue;
      const int link = wheel_body[w] - 1;
      const Eigen::Vector3d com = eig(mb->localPosToWorld(link, btVector3(0, 0, 0)));
      mb->addLinkForce(link, bt(contacts[w].force));
      mb->addLinkTorque(link, bt((s.center - com).cross(contacts[w].force) + contacts[w].moment));
    }
  }

  // One semi-implicit Euler step of the constrained dynamics: free velocities from Bullet's ABA,
  // projection onto the mimic constraints, then positions from the projected velocities. (A
  // btMultiBodyDynamicsWorld's stepSimulation would integrate positions before we could project,
  // and nothing here needs its constraint solver: every contact is a force element.)
  void step() {
    applyWheelForces();  // also updates the kinematics the rigid contacts use
    applyRigidContacts();
    const btVector3 g = bt(model.gravity());
    mb->addBaseForce(mb->getBaseMass() * g);
    for (int l = 0; l < mb->getNumLinks(); ++l) mb->addLinkForce(l, mb->getLinkMass(l) * g);
    for (const model::Joint& j : model.joints()) mb->addJointTorque(j.body - 1, efforts[j.index]);
    applyEndStops();
    mb->computeAccelerationsArticulatedBodyAlgorithmMultiDof(dt, scratch_r, scratch_v, scratch_m,
                                                             false, false, false);
    projectMimics();
    mb->stepPositionsMultiDof(dt);
    for (const Mimic& mm : mimics)
      mb->setJointPos(mm.link, mm.scale * mb->getJointPos(mm.master_link) + mm.offset);
    mb->clearForcesAndTorques();
    time += dt;
    pull();
  }
};

Simulation::Simulation(const model::Model& model, const terrain::Terrain& terrain,
                       SimulationOptions options)
    : impl_(std::make_unique<Impl>(model, terrain, options)) {
  impl_->push();
}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::setState(const Eigen::VectorXd& q, const Eigen::VectorXd& u) {
  if (q.size() != impl_->model.nq() || u.size() != impl_->model.nu())
    throw std::invalid_argument("Simulation::setState: expected q of size n_q and u of size n_u");
  for (auto& c : impl_->soil_contacts) c.reset();  // a new state starts with unloaded patches
  impl_->crashed = false;
  impl_->q = q;
  impl_->u = u;
  impl_->push();
}

void Simulation::state(Eigen::VectorXd& q, Eigen::VectorXd& u) const {
  q = impl_->q;
  u = impl_->u;
}

void Simulation::setJointEfforts(const Eigen::VectorXd& efforts) {
  if (efforts.size() != impl_->model.nJoints())
    throw std::invalid_argument("Simulation::setJointEfforts: expected one effort per joint");
  impl_->efforts = efforts;
}

void Simulation::step() { impl_->step(); }
double Simulation::time() const { return impl_->time; }
double Simulation::timeStep() const { return impl_->dt; }
const WheelContact& Simulation::wheelContact(int wheel) const { return impl_->contacts.at(wheel); }

std::array<WheelSoilContact, Simulation::kWheels> Simulation::soilStates() const {
  return impl_->soil_contacts;
}

void Simulation::setSoilStates(const std::array<WheelSoilContact, kWheels>& states) {
  impl_->soil_contacts = states;
}

const WheelGeometry& Simulation::wheelGeometry(int wheel) const {
  return impl_->wheels.at(static_cast<size_t>(wheel));
}
int Simulation::rigidContactPoints() const { return impl_->rigid_points_in_contact; }

const terrain::HeightField& Simulation::terrainTruth() const { return impl_->terrain.truth; }

double Simulation::bodyClearance() const {
  const Impl& m = *impl_;
  double lowest = std::numeric_limits<double>::infinity();
  for (const Impl::RigidBodyPoints& rb : m.clearance)
    for (const Eigen::Vector3d& local : rb.points) {
      const Eigen::Vector3d p = m.data.p_world[rb.body] + m.data.R_world[rb.body] * local;
      if (const std::optional<double> h = m.terrain.truth.tryHeight(p.x(), p.y()))
        lowest = std::min(lowest, p.z() - *h);
    }
  return lowest;
}
bool Simulation::crashed() const { return impl_->crashed; }
const Eigen::VectorXd& Simulation::endStopEfforts() const { return impl_->end_stop_efforts; }
const Eigen::Matrix3d& Simulation::principalAxes(int body) const { return impl_->V.at(body); }

double Simulation::mimicError() const {
  double worst = 0.0;
  for (int i = 1; i < impl_->model.nBodies(); ++i) {
    const model::Body& b = impl_->model.body(i);
    if (b.scale == 1.0 && b.offset == 0.0) continue;
    const int master = impl_->model.joint(b.joint).body;
    const double expected = b.scale * impl_->mb->getJointPos(master - 1) + b.offset;
    worst = std::max(worst, std::abs(impl_->mb->getJointPos(i - 1) - expected));
  }
  return worst;
}

Eigen::Vector3d Simulation::bulletCenterOfMass(int body) const {
  if (body == 0) return eig(impl_->mb->getBasePos());
  return eig(impl_->mb->localPosToWorld(body - 1, btVector3(0, 0, 0)));
}

Eigen::Matrix3d Simulation::bulletPrincipalFrame(int body) const {
  if (body == 0) return eigRot(impl_->mb->getWorldToBaseRot().inverse());
  const btMatrix3x3 m = impl_->mb->localFrameToWorld(body - 1, btMatrix3x3::getIdentity());
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = m[r][c];
  return R;
}

}  // namespace walkex::twin
