// The offscreen renderer, checked on pixels where the scene puts things (not against a golden
// image a Mesa update would break): the machine where its pose projects, the mud patch where the
// terrain spec puts it, a lifted wheel drawn above the ground beside it; with the machine left
// out, the machine's checks fail.
#include <filesystem>

#include <gtest/gtest.h>

#include "walkex/model/data.hpp"
#include "walkex/model/kinematics.hpp"
#include "walkex/model/load.hpp"
#include "walkex/render/renderer.hpp"
#include "walkex/terrain/generate.hpp"

namespace walkex::render {
namespace {

struct Scene {
  model::Model model = model::loadModel(model::defaultUrdfPath(), model::defaultMachinePath());
  terrain::Terrain terrain = terrain::generate(terrain::parseTerrainSpec(R"(
extent: {x: [-12, 16], y: [-12, 12]}
resolution: 0.1
mud:
  - {center: [8, 0], semi_axes: [2, 2], soil: {k_c: 13190, k_phi: 692150, n: 0.5, cohesion: 2070, friction_angle_deg: 10}}
)",
                                                                         "scene.yaml"),
                                               1);
  std::vector<Visual> visuals = loadVisuals(model, model::defaultUrdfPath());
};

const Scene& scene() {
  static const Scene s;
  return s;
}

Eigen::VectorXd standing() {
  const Scene& s = scene();
  Eigen::VectorXd q = s.model.nominalConfiguration();
  model::Data d(s.model);
  model::forwardKinematics(s.model, d, q);
  q[2] = s.model.wheelRadius() - d.p_frame[s.model.frameId("LH_WHEEL_CENTER")].z();
  return q;
}

/// Machine yellow under any lighting: red and green well above blue.
bool yellow(const std::array<std::uint8_t, 3>& c) { return c[0] > c[2] + 60 && c[1] > c[2] + 30; }
bool dark(const std::array<std::uint8_t, 3>& c) { return c[0] < 60 && c[1] < 60 && c[2] < 60; }

std::array<std::uint8_t, 3> pixel(const Renderer& r, const Image& img, const Eigen::Vector3d& p) {
  const std::optional<Eigen::Vector2d> px = r.project(p);
  EXPECT_TRUE(px);
  const int x = static_cast<int>(px->x()), y = static_cast<int>(px->y());
  EXPECT_TRUE(x >= 0 && y >= 0 && x < img.width && y < img.height) << x << ", " << y;
  return img.at(std::clamp(x, 0, img.width - 1), std::clamp(y, 0, img.height - 1));
}

TEST(Renderer, TheMachineIsWhereItsPoseProjects) {
  const Scene& s = scene();
  Renderer r(s.model, s.terrain, s.visuals, 400, 300);
  FrameState f;
  f.q = standing();
  model::Data d(s.model);
  model::forwardKinematics(s.model, d, f.q);
  const Eigen::Vector3d cabin = d.p_frame[s.model.frameId("CABIN")];
  const Eigen::Vector3d base = d.p_frame[s.model.frameId("BASE")];
  for (const View view : {View::kChase, View::kSide, View::kTop}) {
    const Image with = r.render(f, view);
    EXPECT_TRUE(yellow(pixel(r, with, base))) << viewName(view);
    EXPECT_TRUE(yellow(pixel(r, with, cabin + Eigen::Vector3d(0, 0, 0.3)))) << viewName(view);
    // Left out, the same pixels are ground or sky.
    f.draw_machine = false;
    const Image without = r.render(f, view);
    EXPECT_FALSE(yellow(pixel(r, without, base))) << viewName(view);
    f.draw_machine = true;
  }
  // Moved 5 m ahead, it is drawn there: the camera follows, the machine stays at the centre, and
  // the ground where it stood is ground.
  f.q[0] += 5.0;
  const Image moved = r.render(f, View::kTop);
  EXPECT_TRUE(yellow(pixel(r, moved, base + Eigen::Vector3d(5.0, 0, 0))));
  EXPECT_FALSE(yellow(pixel(r, moved, Eigen::Vector3d(base.x() - 1.5, base.y(), 0.0))));
}

TEST(Renderer, TheMudPatchHasTheMudColourWhereTheSpecPutsIt) {
  const Scene& s = scene();
  Renderer r(s.model, s.terrain, s.visuals, 400, 300);
  FrameState f;
  f.q = standing();
  f.q[0] = 8.0;
  f.q[1] = 6.0;  // beside the patch, looking down: patch and firm ground both in view
  f.draw_machine = false;
  const Image img = r.render(f, View::kTop);
  const auto mud = pixel(r, img, {8.0, 0.5, 0.0});
  const auto firm = pixel(r, img, {8.0, 3.5, 0.0});
  const auto rim = pixel(r, img, {8.0, 1.7, 0.0});  // inside, near its edge
  // Mud is brown (red over green over blue) and darker than the firm ground's green.
  EXPECT_GT(mud[0], mud[1]);
  EXPECT_GT(mud[1], mud[2]);
  EXPECT_GT(firm[1], firm[0]);
  EXPECT_LT(mud[0] + mud[1] + mud[2], firm[0] + firm[1] + firm[2]);
  EXPECT_GT(rim[0], rim[1]);
}

TEST(Renderer, ALiftedWheelIsDrawnAboveTheGroundBesideIt) {
  const Scene& s = scene();
  const model::Model& m = s.model;
  Renderer r(m, s.terrain, s.visuals, 600, 400);
  FrameState f;
  f.q = standing();
  // Lift LF by its HFE, as a bump under it would: its wheel centre rises.
  model::Data d(m);
  model::forwardKinematics(m, d, f.q);
  const double before = d.p_frame[m.frameId("LF_WHEEL_CENTER")].z();
  f.q[m.joint(m.jointId("LF_HFE")).q_index] -= 0.25;
  model::forwardKinematics(m, d, f.q);
  const Eigen::Vector3d lf = d.p_frame[m.frameId("LF_WHEEL_CENTER")];
  const Eigen::Vector3d lh = d.p_frame[m.frameId("LH_WHEEL_CENTER")];
  ASSERT_GT(lf.z() - before, 0.15);
  const double radius = m.wheelRadius();
  const Image img = r.render(f, View::kSide);
  // The wheel itself, dark, at its centre and just above its lowest point.
  EXPECT_TRUE(dark(pixel(r, img, lf)));
  EXPECT_TRUE(dark(pixel(r, img, lf - Eigen::Vector3d(0, 0, radius - 0.05))));
  // Below it, the gap to the ground is not wheel; under LH, standing, the same height is.
  EXPECT_FALSE(dark(pixel(r, img, lf - Eigen::Vector3d(0, 0, radius + 0.08))));
  EXPECT_TRUE(dark(pixel(r, img, {lh.x(), lh.y(), lf.z() - radius - 0.08})));
  f.draw_machine = false;
  EXPECT_FALSE(dark(pixel(r, r.render(f, View::kSide), lf)));
}

TEST(Renderer, PngIsWrittenWholeOrNotAtAll) {
  const Scene& s = scene();
  Renderer r(s.model, s.terrain, s.visuals, 64, 48);
  FrameState f;
  f.q = standing();
  const std::string path = (std::filesystem::temp_directory_path() / "walkex_frame.png").string();
  writePng(r.render(f, View::kChase), path);
  EXPECT_GT(std::filesystem::file_size(path), 100u);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  EXPECT_THROW(writePng(r.render(f, View::kChase), "/nonexistent/dir/frame.png"),
               std::runtime_error);
  EXPECT_THROW(Renderer(s.model, s.terrain, s.visuals, 0, 48), std::invalid_argument);
  f.q[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(r.render(f, View::kTop), std::invalid_argument);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace walkex::render
