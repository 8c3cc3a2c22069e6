// Loading the machine description: the asset's own consistency (masses, CoM and inertias from
// an independent walk over the URDF) and clear errors for bad files.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Geometry>

#include "model_fixtures.hpp"
#include "walkex/common/config/field.hpp"
#include "walkex/model/center_of_mass.hpp"
#include "walkex/model/errors.hpp"

namespace walkex::model {
namespace {

using test::heap;
using test::readText;
using ::testing::AllOf;
using ::testing::HasSubstr;

/// A scratch directory with a mutated copy of the assets, so messages name real files.
class BadAssets : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("walkex_load_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    urdf_ = readText(defaultUrdfPath());
    yaml_ = readText(defaultMachinePath());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  static void replaceOnce(std::string& text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }

  /// Writes both files and returns the error's message ("" if loading succeeded): a ModelError
  /// for the URDF and the two files' agreement, a ConfigError for machine.yaml alone.
  std::string loadError() {
    const std::string u = (dir_ / "heap.urdf").string(), y = (dir_ / "machine.yaml").string();
    std::ofstream(u) << urdf_;
    std::ofstream(y) << yaml_;
    try {
      loadModel(u, y);
    } catch (const ModelError& e) {
      return e.what();
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }

  static int lineOf(const std::string& text, const std::string& needle) {
    const size_t at = text.find(needle);
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  }

  std::filesystem::path dir_;
  std::string urdf_, yaml_;
};

TEST_F(BadAssets, UnchangedCopyLoads) { EXPECT_EQ(loadError(), ""); }

TEST_F(BadAssets, MalformedXmlNamesFileAndLine) {
  replaceOnce(urdf_, "<link name=\"CABIN\">", "<link name=CABIN>");
  const int line = lineOf(urdf_, "<link name=CABIN>");
  EXPECT_THAT(loadError(), AllOf(HasSubstr("heap.urdf:" + std::to_string(line) + ": XML"),
                                 HasSubstr("malformed")));
}

TEST_F(BadAssets, MachineJointMissingFromUrdf) {
  replaceOnce(yaml_, "  RH_STEER:\n", "  RH_STEERING:\n");
  const int line = lineOf(yaml_, "  RH_STEERING:");
  EXPECT_THAT(loadError(),
              AllOf(HasSubstr("machine.yaml:" + std::to_string(line)),
                    HasSubstr("joints.RH_STEERING"), HasSubstr("no joint of that name")));
}

TEST_F(BadAssets, UrdfJointMissingFromMachine) {
  const size_t at = yaml_.find("  RH_WHEEL:\n");
  yaml_.erase(at, yaml_.find("  # ---- arm", at) - at);
  EXPECT_THAT(loadError(), AllOf(HasSubstr("machine.yaml"), HasSubstr("'RH_WHEEL'"),
                                 HasSubstr("expected an entry")));
}

TEST_F(BadAssets, UnknownActuationMode) {
  replaceOnce(yaml_, "  BOOM:\n    mode: torque", "  BOOM:\n    mode: pressure");
  EXPECT_THAT(loadError(),
              AllOf(HasSubstr("machine.yaml:" + std::to_string(lineOf(yaml_, "mode: pressure"))),
                    HasSubstr("joints.BOOM.mode"),
                    HasSubstr("expected one of torque, velocity, got 'pressure'")));
}

TEST_F(BadAssets, EncoderNotABoolean) {
  replaceOnce(yaml_, "  BOOM:\n    mode: torque\n    encoder: true",
              "  BOOM:\n    mode: torque\n    encoder: maybe");
  EXPECT_THAT(
      loadError(),
      AllOf(HasSubstr("machine.yaml:" + std::to_string(lineOf(yaml_, "encoder: maybe"))),
            HasSubstr("joints.BOOM.encoder"), HasSubstr("expected true or false, got 'maybe'")));
}

TEST_F(BadAssets, AJointNameTheXmlReadersReadDifferentlyIsRefusedNotThrownPast) {
  // Found by the config fuzz target: urdfdom and the XML index disagreed on "R&_WHEEL" and the
  // document-order lookup threw std::out_of_range past every reader.
  replaceOnce(urdf_, "<joint name=\"RF_WHEEL\"", "<joint name=\"R&_WHEEL\"");
  const std::string e = loadError();
  EXPECT_NE(e.find("heap.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("joint 'R"), std::string::npos) << e;
  EXPECT_NE(e.find("every XML reader"), std::string::npos) << e;
}

TEST_F(BadAssets, NegativeMass) {
  replaceOnce(urdf_, "<mass value=\"4400\"/>", "<mass value=\"-4400\"/>");
  EXPECT_THAT(
      loadError(),
      AllOf(HasSubstr("heap.urdf:" + std::to_string(lineOf(urdf_, "<link name=\"CABIN\">"))),
            HasSubstr("link 'CABIN'"), HasSubstr("expected a mass in (0, 1e6]")));
}

TEST_F(BadAssets, AMassNoLinkHasIsRefused) {
  for (const char* mass : {"1e308", "nan", "inf"}) {
    std::string original = urdf_;
    replaceOnce(urdf_, "<mass value=\"4400\"/>", std::string("<mass value=\"") + mass + "\"/>");
    EXPECT_THAT(loadError(), AllOf(HasSubstr("link 'CABIN'"), HasSubstr("<mass>"))) << mass;
    urdf_ = original;
  }
}

TEST_F(BadAssets, InertiaBreakingTheTriangleInequalityIsRefused) {
  // Positive definite, yet no mass distribution has principal moments 1, 1, 10.
  const size_t link = urdf_.find("<link name=\"CABIN\">");
  const size_t at = urdf_.find("<inertia ", link);
  const size_t end = urdf_.find("/>", at);
  urdf_.replace(at, end - at,
                "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"10\"");
  EXPECT_THAT(loadError(), AllOf(HasSubstr("link 'CABIN'"), HasSubstr("<inertia>"),
                                 HasSubstr("triangle inequality")));
}

TEST_F(BadAssets, NonPositiveDefiniteInertia) {
  const size_t link = urdf_.find("<link name=\"BOOM_LINK\">");
  const size_t at = urdf_.find("ixy=\"0\"", link);
  urdf_.replace(at, 7, "ixy=\"1e6\"");
  EXPECT_THAT(loadError(), AllOf(HasSubstr("link 'BOOM_LINK'"), HasSubstr("<inertia>"),
                                 HasSubstr("positive-definite")));
}

TEST_F(BadAssets, UrdfLimitDisagreesWithMachine) {
  replaceOnce(urdf_, "lower=\"-1.34\" upper=\"0.44\"", "lower=\"-1.34\" upper=\"0.5\"");
  EXPECT_THAT(loadError(), AllOf(HasSubstr("joint 'BOOM' <limit> upper"),
                                 HasSubstr("expected 0.44"), HasSubstr("machine.yaml:")));
}

TEST_F(BadAssets, MimicOfUnknownJoint) {
  replaceOnce(urdf_, "<mimic joint=\"LF_HFE\"", "<mimic joint=\"LF_KNEE\"");
  EXPECT_THAT(loadError(), AllOf(HasSubstr("joint 'LF_PARALLEL' <mimic>"), HasSubstr("LF_KNEE")));
}

TEST_F(BadAssets, MalformedYamlNamesLine) {
  replaceOnce(yaml_, "    mode: torque\n", "    mode: [torque\n");
  EXPECT_THAT(loadError(), AllOf(HasSubstr("machine.yaml:"), HasSubstr("YAML")));
}

TEST_F(BadAssets, MissingFile) {
  EXPECT_THROW(loadModel((dir_ / "nope.urdf").string(), defaultMachinePath()), ModelError);
}

// ---- the asset itself -----------------------------------------------------------------------

/// An independent forward kinematics straight from urdfdom: link poses as products of joint
/// origins and joint motions (mimics through their multiplier), no merging, no Model.
void walkUrdf(const urdf::ModelInterface& urdf, const urdf::LinkConstSharedPtr& link,
              const Eigen::Isometry3d& pose, const std::map<std::string, double>& q, double& mass,
              Eigen::Vector3d& first) {
  if (link->inertial) {
    const auto& p = link->inertial->origin.position;
    mass += link->inertial->mass;
    first += link->inertial->mass * (pose * Eigen::Vector3d(p.x, p.y, p.z));
  }
  for (const auto& j : link->child_joints) {
    const auto& o = j->parent_to_joint_origin_transform;
    Eigen::Isometry3d T =
        pose * Eigen::Translation3d(o.position.x, o.position.y, o.position.z) *
        Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z);
    const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
    double value = 0.0;
    if (j->mimic)
      value = j->mimic->multiplier * q.at(j->mimic->joint_name) + j->mimic->offset;
    else if (q.count(j->name))
      value = q.at(j->name);
    if (j->type == urdf::Joint::PRISMATIC)
      T = T * Eigen::Translation3d(value * axis);
    else if (j->type != urdf::Joint::FIXED)
      T = T * Eigen::AngleAxisd(value, axis);
    walkUrdf(urdf, urdf.getLink(j->child_link_name), T, q, mass, first);
  }
}

TEST(HeapAsset, TotalMassAndCenterOfMassEqualADirectSumOverLinks) {
  const Model& model = heap();
  const auto urdf = urdf::parseURDF(readText(defaultUrdfPath()));
  ASSERT_TRUE(urdf);
  Data data(model);
  std::mt19937 rng(67);
  for (int c = 0; c < 10; ++c) {
    Eigen::VectorXd q = randomConfiguration(model, rng);
    std::map<std::string, double> joint_q;
    for (const Joint& j : model.joints()) joint_q[j.name] = q[j.q_index];
    const Eigen::Quaterniond quat = model::baseQuaternion(q);
    const Eigen::Isometry3d base = Eigen::Translation3d(q.head<3>()) * quat;
    double mass = 0.0;
    Eigen::Vector3d first = Eigen::Vector3d::Zero();
    walkUrdf(*urdf, urdf->getRoot(), base, joint_q, mass, first);
    EXPECT_NEAR(model.totalMass(), mass, 1e-9);
    forwardKinematics(model, data, q);
    centerOfMass(model, data);
    EXPECT_LE((data.com - first / mass).norm(), 1e-12) << "configuration " << c;
  }
  // MACHINE.md: ≈ 14.6 t in all.
  EXPECT_NEAR(model.totalMass(), 14631.0, 1.0);
}

TEST(HeapAsset, InertiasFollowFromCollisionShapes) {
  const auto urdf = urdf::parseURDF(readText(defaultUrdfPath()));
  std::vector<urdf::LinkSharedPtr> links;
  urdf->getLinks(links);
  int checked = 0;
  for (const auto& link : links) {
    if (!link->inertial) continue;
    ASSERT_TRUE(link->collision) << link->name << " has mass but no collision shape";
    const auto& in = *link->inertial;
    const auto& pc = link->collision->origin.position;
    const auto& pi = in.origin.position;
    EXPECT_NEAR(pc.x, pi.x, 1e-9);
    EXPECT_NEAR(pc.y, pi.y, 1e-9);
    EXPECT_NEAR(pc.z, pi.z, 1e-9);
    const double m = in.mass;
    Eigen::Vector3d expected;
    if (auto box = std::dynamic_pointer_cast<urdf::Box>(link->collision->geometry)) {
      const double x = box->dim.x, y = box->dim.y, z = box->dim.z;
      expected << m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12;
    } else if (auto cyl = std::dynamic_pointer_cast<urdf::Cylinder>(link->collision->geometry)) {
      EXPECT_NEAR(cyl->radius, 0.6296, 1e-12) << link->name;
      // The cylinder is turned so that its axis is the wheel axis y.
      const double r = cyl->radius, l = cyl->length;
      expected << m * (3 * r * r + l * l) / 12, m * r * r / 2, m * (3 * r * r + l * l) / 12;
    } else {
      FAIL() << link->name << ": expected a box or a cylinder";
    }
    EXPECT_NEAR(in.ixx, expected.x(), 1e-4 * expected.x()) << link->name;
    EXPECT_NEAR(in.iyy, expected.y(), 1e-4 * expected.y()) << link->name;
    EXPECT_NEAR(in.izz, expected.z(), 1e-4 * expected.z()) << link->name;
    ++checked;
  }
  EXPECT_EQ(checked, 27);  // 1 base + 2×5 front + 2×4 hind + 8 arm links
}

TEST(HeapAsset, ModesAndEncodersFollowThePaper) {
  const Model& model = heap();
  for (const Joint& j : model.joints()) {
    const bool velocity_only =
        j.name.ends_with("_WHEEL") || j.name == "TURN" || j.name == "EE_ROLL" || j.name == "EE_YAW";
    EXPECT_EQ(j.mode, velocity_only ? ActuationMode::kVelocity : ActuationMode::kTorque) << j.name;
    EXPECT_EQ(j.has_encoder, !j.name.ends_with("_WHEEL")) << j.name;
  }
}

TEST(HeapAsset, NamedFramesExist) {
  const Model& model = heap();
  for (const char* f : {"BASE", "LF_WHEEL_CENTER", "RF_WHEEL_CENTER", "LH_WHEEL_CENTER",
                        "RH_WHEEL_CENTER", "SHOVEL"})
    EXPECT_TRUE(model.hasFrame(f)) << f;
  EXPECT_THROW(model.frameId("NOPE"), std::out_of_range);
}

}  // namespace
}  // namespace walkex::model

namespace walkex::model {
namespace {

TEST(HeapAsset, LegsAndWheelRadiiComeFromTheKinematicTree) {
  // The oracle: urdfdom's own parse of the wheel links' collision cylinders, and the legs' joint
  // names (the model decides membership from the tree, not from the names).
  const Model model = loadModel(defaultUrdfPath(), defaultMachinePath());
  const auto urdf = urdf::parseURDF(test::readText(defaultUrdfPath()));
  for (int l = 0; l < kLegs; ++l) {
    const auto wheel = urdf->getLink(std::string(kLegNames[l]) + "_WHEEL_LINK");
    ASSERT_TRUE(wheel);
    const auto cyl = std::dynamic_pointer_cast<urdf::Cylinder>(wheel->collision->geometry);
    ASSERT_TRUE(cyl);
    EXPECT_EQ(model.wheelRadius(l), cyl->radius) << kLegNames[l];
  }
  int in_legs = 0;
  for (const Joint& j : model.joints()) {
    EXPECT_EQ(j.index, j.u_index - 6) << j.name;
    EXPECT_EQ(&model.joints()[j.index], &j);
    int by_name = -1;
    for (int l = 0; l < kLegs; ++l)
      if (j.name.rfind(std::string(kLegNames[l]) + "_", 0) == 0) by_name = l;
    EXPECT_EQ(j.leg, by_name) << j.name;
    in_legs += j.leg >= 0;
  }
  EXPECT_EQ(in_legs, 16);  // HAA, HFE, STEER, WHEEL per leg (the PARALLEL joints are mimics)
}

TEST(HeapAsset, ALegWithoutAWheelCylinderIsRefusedNamingTheLeg) {
  std::string xml = test::readText(defaultUrdfPath());
  const size_t link = xml.find("<link name=\"RH_WHEEL_LINK\">");
  ASSERT_NE(link, std::string::npos);
  const size_t collision = xml.find("<collision>", link);
  const std::string cylinder = "<cylinder radius=\"0.6296\" length=\"0.6\"/>";
  const size_t at = xml.find(cylinder, collision);
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, cylinder.size(), "<box size=\"0.6 0.6 0.6\"/>");
  const MachineConfig machine = loadMachineConfig(defaultMachinePath());
  try {
    buildModel(xml, "edited.urdf", &machine);
    FAIL() << "a wheel without its cylinder was accepted";
  } catch (const ModelError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("RH_WHEEL_CENTER: expected the leg's wheel"));
  }
}

}  // namespace
}  // namespace walkex::model
