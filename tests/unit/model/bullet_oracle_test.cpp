// An independent oracle for the dynamics: Bullet's btMultiBody (Featherstone ABA, double
// precision) built here directly from urdfdom, without our tree builder.
//
// 1. A variant of HEAP whose parallelogram joints are fixed (no mimic): Bullet's forward
//    dynamics q̈ under a random τ must satisfy our M q̈ + h = τ.
// 2. HEAP itself: Bullet has no mimic joints, so it sees the PARALLEL joints as free. Its
//    expanded M_ext and h_ext (recovered column by column from forward dynamics) contracted with
//    the constant map G from our velocities to its velocities must equal our M and h.
#include <map>

#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLink.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <fstream>
#include <sstream>

#include "model_fixtures.hpp"
#include "walkex/model/crba.hpp"
#include "walkex/model/rnea.hpp"

static_assert(sizeof(btScalar) == 8, "the oracle must run Bullet in double precision");

namespace walkex::model {
namespace {

using test::readText;

btVector3 bt(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

/// A btMultiBody mirroring a URDF, plus the map from our velocities to Bullet's.
class BulletMirror {
 public:
  BulletMirror(const std::string& xml, const Model& model) : model_(model) {
    urdf_ = urdf::parseURDF(xml);
    EXPECT_TRUE(urdf_);
    const auto root = urdf_->getRoot();
    collect(root);
    const auto& base_in = *root->inertial;
    EXPECT_EQ(bt(base_in.origin.position).length(), 0.0) << "base CoM must be at BASE here";
    mb_ = std::make_unique<btMultiBody>(static_cast<int>(links_.size()), base_in.mass,
                                        btVector3(base_in.ixx, base_in.iyy, base_in.izz), false,
                                        false);
    base_mass_ = base_in.mass;
    for (size_t i = 0; i < links_.size(); ++i) setupLink(static_cast<int>(i));
    mb_->finalizeMultiDof();
    mb_->setLinearDamping(0);
    mb_->setAngularDamping(0);
    mb_->setMaxCoordinateVelocity(1e12);
    mb_->setUseGyroTerm(true);
    n_ext_ = 6 + mb_->getNumDofs();
    buildMap();
  }

  int nExt() const { return n_ext_; }

  /// G (n_ext × n_u): Bullet's velocities [ω_I; v_I; q̇_links] = G(q) u. Only the base block
  /// depends on q (ω_I = R ω_B), and d/dt(R ω_B) = R ω̇_B, so accelerations map by G too.
  Eigen::MatrixXd velocityMap(const Eigen::VectorXd& q) const {
    Eigen::MatrixXd G = G_;
    G.block<3, 3>(0, 3) = model::baseQuaternion(q).toRotationMatrix();
    return G;
  }

  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& u) {
    const Eigen::Quaterniond quat = model::baseQuaternion(q);
    mb_->setBasePos(btVector3(q[0], q[1], q[2]));
    mb_->setWorldToBaseRot(btQuaternion(quat.x(), quat.y(), quat.z(), quat.w()).inverse());
    const Eigen::VectorXd u_ext = velocityMap(q) * u;
    mb_->setBaseOmega(btVector3(u_ext[0], u_ext[1], u_ext[2]));
    mb_->setBaseVel(btVector3(u_ext[3], u_ext[4], u_ext[5]));
    for (size_t i = 0; i < links_.size(); ++i) {
      if (dof_body_[i] < 0) continue;
      const Body& b = model_.body(dof_body_[i]);
      mb_->setJointPos(static_cast<int>(i), b.scale * q[b.q_index] + b.offset);
      mb_->setJointVel(static_cast<int>(i),
                       u_ext[6 + mb_->getLink(static_cast<int>(i)).m_dofOffset]);
    }
    state_ = Eigen::Map<const Eigen::VectorXd>(mb_->getVelocityVector(), n_ext_);
  }

  /// Bullet's accelerations under gravity and generalised forces tau_ext = [torque_I; force_I;
  /// joint efforts]. Requires setState; leaves the state as it was.
  Eigen::VectorXd forwardDynamics(const Eigen::VectorXd& tau_ext) {
    mb_->clearForcesAndTorques();
    const btVector3 g(0, 0, -9.81);
    mb_->addBaseForce(base_mass_ * g + btVector3(tau_ext[3], tau_ext[4], tau_ext[5]));
    mb_->addBaseTorque(btVector3(tau_ext[0], tau_ext[1], tau_ext[2]));
    for (int i = 0; i < mb_->getNumLinks(); ++i) {
      mb_->addLinkForce(i, mb_->getLinkMass(i) * g);
      if (mb_->getLink(i).m_dofCount == 1)
        mb_->addJointTorque(i, tau_ext[6 + mb_->getLink(i).m_dofOffset]);
    }
    btAlignedObjectArray<btScalar> r;
    btAlignedObjectArray<btVector3> v;
    btAlignedObjectArray<btMatrix3x3> m;
    // dt = 1: the velocities advance by exactly one acceleration.
    mb_->computeAccelerationsArticulatedBodyAlgorithmMultiDof(1.0, r, v, m, false, false, false);
    const Eigen::VectorXd after =
        Eigen::Map<const Eigen::VectorXd>(mb_->getVelocityVector(), n_ext_);
    restoreVelocities();
    return after - state_;
  }

 private:
  void collect(const urdf::LinkConstSharedPtr& link) {
    for (const auto& child : link->child_links) {
      if (!child->inertial) {
        EXPECT_TRUE(child->child_links.empty()) << child->name << ": massless links must be leaves";
        continue;  // a pure frame: nothing for Bullet to simulate
      }
      links_.push_back(child);
      collect(child);
    }
  }

  int indexOf(const std::string& link) const {
    for (size_t i = 0; i < links_.size(); ++i)
      if (links_[i]->name == link) return static_cast<int>(i);
    return -1;
  }

  void setupLink(int i) {
    const auto& link = links_[i];
    const auto& joint = link->parent_joint;
    const auto parent = link->getParent();
    const int parent_index = indexOf(parent->name);
    const auto& rot = joint->parent_to_joint_origin_transform.rotation;
    EXPECT_NEAR(rot.w, 1.0, 1e-12) << joint->name << ": the mirror assumes zero origin rotations";
    const auto& in = *link->inertial;
    EXPECT_EQ(in.ixy, 0.0);
    EXPECT_EQ(in.ixz, 0.0);
    EXPECT_EQ(in.iyz, 0.0);
    const btVector3 inertia(in.ixx, in.iyy, in.izz);
    const btVector3 parent_com = bt(parent->inertial->origin.position);
    const btVector3 pivot = bt(joint->parent_to_joint_origin_transform.position) - parent_com;
    const btVector3 com = bt(in.origin.position);
    const btQuaternion identity(0, 0, 0, 1);
    switch (joint->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        mb_->setupRevolute(i, in.mass, inertia, parent_index, identity, bt(joint->axis), pivot, com,
                           true);
        break;
      case urdf::Joint::PRISMATIC:
        mb_->setupPrismatic(i, in.mass, inertia, parent_index, identity, bt(joint->axis), pivot,
                            com, true);
        break;
      case urdf::Joint::FIXED:
        mb_->setupFixed(i, in.mass, inertia, parent_index, identity, pivot, com, true);
        break;
      default:
        ADD_FAILURE() << "unsupported joint " << joint->name;
    }
  }

  void buildMap() {
    G_ = Eigen::MatrixXd::Zero(n_ext_, model_.nu());
    G_.block<3, 3>(3, 0).setIdentity();  // v_I
    dof_body_.assign(links_.size(), -1);
    for (size_t i = 0; i < links_.size(); ++i) {
      if (mb_->getLink(static_cast<int>(i)).m_dofCount == 0) continue;
      const int b = model_.bodyId(links_[i]->name);
      dof_body_[i] = b;
      G_(6 + mb_->getLink(static_cast<int>(i)).m_dofOffset, model_.body(b).u_index) =
          model_.body(b).scale;
    }
  }

  void restoreVelocities() {
    mb_->setBaseOmega(btVector3(state_[0], state_[1], state_[2]));
    mb_->setBaseVel(btVector3(state_[3], state_[4], state_[5]));
    for (int i = 0; i < mb_->getNumLinks(); ++i)
      if (mb_->getLink(i).m_dofCount == 1)
        mb_->setJointVel(i, state_[6 + mb_->getLink(i).m_dofOffset]);
  }

  const Model& model_;
  urdf::ModelInterfaceSharedPtr urdf_;
  std::vector<urdf::LinkConstSharedPtr> links_;
  std::vector<int> dof_body_;
  std::unique_ptr<btMultiBody> mb_;
  double base_mass_ = 0.0;
  int n_ext_ = 0;
  Eigen::MatrixXd G_;
  Eigen::VectorXd state_;
};

TEST(BulletOracle, ForwardDynamicsSatisfiesOurEquationsOfMotion) {
  const std::string xml = test::heapWithoutMimics();
  const Model model = buildModel(xml, "heap-without-mimics.urdf", nullptr);
  ASSERT_EQ(model.nJoints(), 23);
  BulletMirror bullet(xml, model);
  ASSERT_EQ(bullet.nExt(), model.nu());
  Data data(model);
  std::mt19937 rng(59);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int c = 0; c < 25; ++c) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd u = test::randomVelocity(model, rng);
    const Eigen::MatrixXd G = bullet.velocityMap(q);  // here a permutation plus R on ω
    // Efforts of the machine's order of magnitude: 10 kN·m on every coordinate.
    Eigen::VectorXd tau(model.nu());
    for (int i = 0; i < model.nu(); ++i) tau[i] = 1e4 * n(rng);
    // Our generalised forces are G-dual to Bullet's: τ = Gᵀ τ_ext, and G is orthogonal here.
    const Eigen::VectorXd tau_ext = G * tau;
    bullet.setState(q, u);
    const Eigen::VectorXd ud = G.transpose() * bullet.forwardDynamics(tau_ext);
    forwardKinematics(model, data, q, u);
    massMatrix(model, data);
    nonlinearEffects(model, data);
    const Eigen::VectorXd lhs = data.M * ud + data.h;
    ASSERT_LE((lhs - tau).norm() / tau.norm(), 1e-6) << "configuration " << c;
  }
}

TEST(BulletOracle, MimicModelEqualsExpandedBulletDynamicsContracted) {
  const std::string xml = readText(defaultUrdfPath());
  const Model& model = test::heap();
  BulletMirror bullet(xml, model);
  ASSERT_EQ(bullet.nExt(), model.nu() + 2);  // the two PARALLEL joints are free in Bullet
  Data data(model);
  std::mt19937 rng(61);
  for (int c = 0; c < 10; ++c) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd u = test::randomVelocity(model, rng);
    bullet.setState(q, u);
    const int n = bullet.nExt();
    const Eigen::VectorXd a0 = bullet.forwardDynamics(Eigen::VectorXd::Zero(n));
    // Unit efforts of 1 kN·m keep the responses far above rounding.
    Eigen::MatrixXd Minv(n, n);
    for (int k = 0; k < n; ++k)
      Minv.col(k) = (bullet.forwardDynamics(1e3 * Eigen::VectorXd::Unit(n, k)) - a0) / 1e3;
    const Eigen::MatrixXd M_ext = Minv.inverse();
    const Eigen::VectorXd h_ext = -M_ext * a0;
    const Eigen::MatrixXd G = bullet.velocityMap(q);
    forwardKinematics(model, data, q, u);
    massMatrix(model, data);
    nonlinearEffects(model, data);
    const Eigen::MatrixXd M_bullet = G.transpose() * M_ext * G;
    const Eigen::VectorXd h_bullet = G.transpose() * h_ext;
    ASSERT_LE((data.M - M_bullet).norm() / M_bullet.norm(), 1e-6) << "configuration " << c;
    ASSERT_LE((data.h - h_bullet).norm() / h_bullet.norm(), 1e-6) << "configuration " << c;
  }
}

}  // namespace
}  // namespace walkex::model
