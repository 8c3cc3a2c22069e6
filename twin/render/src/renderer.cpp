#include "walkex/render/renderer.hpp"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "walkex/model/data.hpp"
#include "walkex/model/kinematics.hpp"

namespace walkex::render {
namespace {

/// Where a point's height differs from the planner's map by more than this, the map does not
/// have what is there: an unmapped feature (map noise and its coarser grid stay below it).
constexpr double kUnmappedM = 0.03;

void glColor(const Eigen::Vector3f& c) { glColor3f(c.x(), c.y(), c.z()); }

void vertex(const Eigen::Vector3d& p) { glVertex3d(p.x(), p.y(), p.z()); }
void normal(const Eigen::Vector3d& n) { glNormal3d(n.x(), n.y(), n.z()); }

/// A unit box's faces (centre at 0, extents ±0.5), as quads, transformed by `T`.
void drawBox(const Eigen::Isometry3d& T, const Eigen::Vector3d& size) {
  static const int kFaces[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3},
                                   {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
  static const double kNormals[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                        {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  Eigen::Vector3d corner[8];
  for (int k = 0; k < 8; ++k)
    corner[k] =
        T * Eigen::Vector3d((k & 1 ? 0.5 : -0.5) * size.x(), (k & 2 ? 0.5 : -0.5) * size.y(),
                            (k & 4 ? 0.5 : -0.5) * size.z());
  glBegin(GL_QUADS);
  for (int f = 0; f < 6; ++f) {
    normal(T.linear() * Eigen::Vector3d(kNormals[f][0], kNormals[f][1], kNormals[f][2]));
    for (int k = 0; k < 4; ++k) vertex(corner[kFaces[f][k]]);
  }
  glEnd();
}

/// A cylinder along its z: a 24-sided prism with its caps.
void drawCylinder(const Eigen::Isometry3d& T, double r, double length) {
  constexpr int kSides = 24;
  const double h = 0.5 * length;
  glBegin(GL_QUAD_STRIP);
  for (int k = 0; k <= kSides; ++k) {
    const double a = 2.0 * M_PI * k / kSides;
    const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0.0);
    normal(T.linear() * radial);
    vertex(T * Eigen::Vector3d(r * radial.x(), r * radial.y(), h));
    vertex(T * Eigen::Vector3d(r * radial.x(), r * radial.y(), -h));
  }
  glEnd();
  for (const double side : {1.0, -1.0}) {
    glBegin(GL_TRIANGLE_FAN);
    normal(T.linear() * Eigen::Vector3d(0, 0, side));
    vertex(T * Eigen::Vector3d(0, 0, side * h));
    for (int k = 0; k <= kSides; ++k) {
      const double a = side * 2.0 * M_PI * k / kSides;
      vertex(T * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), side * h));
    }
    glEnd();
  }
}

void drawSphere(const Eigen::Isometry3d& T, double r) {
  constexpr int kRings = 10, kSides = 16;
  for (int i = 0; i < kRings; ++i) {
    glBegin(GL_QUAD_STRIP);
    for (int k = 0; k <= kSides; ++k)
      for (int j : {i, i + 1}) {
        const double th = M_PI * j / kRings, ph = 2.0 * M_PI * k / kSides;
        const Eigen::Vector3d n(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                                std::cos(th));
        normal(T.linear() * n);
        vertex(T * (r * n));
      }
    glEnd();
  }
}

}  // namespace

struct Renderer::Impl {
  const model::Model& model;
  const terrain::Terrain& terrain;
  std::vector<Visual> visuals;
  int width, height;
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> buffer;  // RGBA, bottom row first
  GLuint terrain_list = 0;
  Eigen::Matrix4d view_matrix = Eigen::Matrix4d::Identity(),
                  projection = Eigen::Matrix4d::Identity();
  model::Data data;

  Impl(const model::Model& m, const terrain::Terrain& t, std::vector<Visual> v, int w, int h)
      : model(m), terrain(t), visuals(std::move(v)), width(w), height(h), data(m) {
    if (w <= 0 || h <= 0 || w > 8192 || h > 8192)
      throw std::invalid_argument("Renderer: expected a size up to 8192 × 8192, got " +
                                  std::to_string(w) + " × " + std::to_string(h));
    context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!context) throw std::runtime_error("Renderer: OSMesa could not create a context");
    buffer.assign(static_cast<size_t>(w) * h * 4, 0);
    makeCurrent();
  }
  ~Impl() {
    if (terrain_list != 0) glDeleteLists(terrain_list, 1);
    OSMesaDestroyContext(context);
  }

  void makeCurrent() {
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height))
      throw std::runtime_error("Renderer: OSMesa could not make its context current");
  }

  Eigen::Vector3f colourAt(double x, double y, double z, double low, double high) const {
    Eigen::Vector3f c = heightColour(z, low, high);
    if (&terrain.soil.at(x, y) != &terrain.soil.ground) c = 0.35f * c + 0.65f * mudColour();
    if (const std::optional<double> m = terrain.map.tryHeight(x, y))
      if (std::abs(z - *m) > kUnmappedM) c = 0.3f * c + 0.7f * unmappedColour();
    return c;
  }

  /// The truth as triangle strips of every `stride`-th sample, compiled once into a display list.
  void buildTerrain(int max_side) {
    const terrain::HeightField& hf = terrain.truth;
    const int stride = std::max(1, (std::max(hf.nx(), hf.ny()) + max_side - 1) / max_side);
    const double low = hf.minHeight(), high = hf.maxHeight();
    terrain_list = glGenLists(1);
    glNewList(terrain_list, GL_COMPILE);
    const auto point = [&](int i, int j) {
      const double x = hf.x0() + i * hf.resolution(), y = hf.y0() + j * hf.resolution();
      const double z = hf.at(i, j);
      glColor(colourAt(x, y, z, low, high));
      normal(hf.normal(x, y));
      glVertex3d(x, y, z);
    };
    for (int j = 0; j + stride < hf.ny(); j += stride) {
      glBegin(GL_TRIANGLE_STRIP);
      for (int i = 0; i < hf.nx(); i += stride) {
        point(i, j);
        point(i, j + stride);
      }
      glEnd();
    }
    glEndList();
  }

  void drawMachine(const Eigen::VectorXd& q) {
    model::forwardKinematics(model, data, q);
    for (const Visual& v : visuals) {
      const Eigen::Isometry3d T = Eigen::Translation3d(data.p_frame[v.frame]) *
                                  Eigen::Quaterniond(data.R_frame[v.frame]) * v.origin;
      glColor(v.wheel ? Eigen::Vector3f(0.12f, 0.12f, 0.12f)
                      : Eigen::Vector3f(0.95f, 0.72f, 0.08f));  // Menzi yellow
      switch (v.shape) {
        case Visual::Shape::kBox:
          drawBox(T, v.size);
          break;
        case Visual::Shape::kCylinder:
          drawCylinder(T, v.size.x(), v.size.z());
          break;
        case Visual::Shape::kSphere:
          drawSphere(T, v.size.x());
          break;
      }
    }
  }

  /// Lines without lighting: paths just above the ground, force arrows.
  void drawOverlays(const FrameState& f) {
    glDisable(GL_LIGHTING);
    glLineWidth(3.0f);
    const auto path = [&](const std::vector<Eigen::Vector3d>& p, const Eigen::Vector3f& c) {
      glColor(c);
      glBegin(GL_LINE_STRIP);
      for (const Eigen::Vector3d& x : p) {
        const double z = terrain.truth.tryHeight(x.x(), x.y()).value_or(x.z());
        glVertex3d(x.x(), x.y(), z + 0.05);
      }
      glEnd();
    };
    path(f.reference_path, Eigen::Vector3f(0.1f, 0.35f, 0.95f));
    path(f.executed_path, Eigen::Vector3f(0.9f, 0.1f, 0.6f));
    // The force arrows start inside the wheel: drawn over everything.
    glDisable(GL_DEPTH_TEST);
    glColor3f(0.9f, 0.05f, 0.05f);
    glBegin(GL_LINES);
    for (int w = 0; w < 4; ++w) {
      if (f.contact_force[w].squaredNorm() == 0.0) continue;
      const Eigen::Vector3d a = f.contact_point[w], b = a + 2e-5 * f.contact_force[w];  // 50 kN/m
      vertex(a);
      vertex(b);
    }
    glEnd();
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
  }

  void setUp(const FrameState& f, View view) {
    const Eigen::Vector3d p = f.q.head<3>();
    const Eigen::Matrix3d R = model::baseQuaternion(f.q).normalized().toRotationMatrix();
    const Camera cam = followCamera(view, p, std::atan2(R(1, 0), R(0, 0)));
    view_matrix = viewMatrix(cam);
    projection = projectionMatrix(cam, static_cast<double>(width) / height);
    glViewport(0, 0, width, height);
    glClearColor(0.78f, 0.86f, 0.95f, 1.0f);  // sky
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(projection.data());
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(view_matrix.data());
    // One sun high over the viewer's shoulder, in world coordinates (set after the view): every
    // face the camera sees is lit from its side.
    const Eigen::Vector3d towards = (cam.eye - cam.target).normalized();
    const Eigen::Vector3d d = (0.5 * towards + Eigen::Vector3d(0.2, 0.1, 0.85)).normalized();
    const GLfloat sun[4] = {static_cast<GLfloat>(d.x()), static_cast<GLfloat>(d.y()),
                            static_cast<GLfloat>(d.z()), 0.0f};
    const GLfloat diffuse[4] = {0.75f, 0.75f, 0.72f, 1.0f}, ambient[4] = {0.35f, 0.35f, 0.38f, 1};
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glLightfv(GL_LIGHT0, GL_POSITION, sun);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    glEnable(GL_NORMALIZE);
    glShadeModel(GL_SMOOTH);
  }

  Image readBack() const {
    Image img{width, height, std::vector<std::uint8_t>(static_cast<size_t>(width) * height * 3)};
    for (int y = 0; y < height; ++y) {
      const std::uint8_t* row = buffer.data() + static_cast<size_t>(height - 1 - y) * width * 4;
      std::uint8_t* out = img.rgb.data() + static_cast<size_t>(y) * width * 3;
      for (int x = 0; x < width; ++x)
        for (int c = 0; c < 3; ++c) out[3 * x + c] = row[4 * x + c];
    }
    return img;
  }
};

Renderer::Renderer(const model::Model& model, const terrain::Terrain& terrain,
                   std::vector<Visual> visuals, int width, int height, int max_terrain_side)
    : impl_(std::make_unique<Impl>(model, terrain, std::move(visuals), width, height)) {
  impl_->buildTerrain(std::max(2, max_terrain_side));
}

Renderer::~Renderer() = default;

Image Renderer::render(const FrameState& f, View view) {
  if (f.q.size() != impl_->model.nq() || !f.q.allFinite())
    throw std::invalid_argument("Renderer::render: expected a finite configuration of size n_q");
  impl_->makeCurrent();
  impl_->setUp(f, view);
  glCallList(impl_->terrain_list);
  if (f.draw_machine) impl_->drawMachine(f.q);
  impl_->drawOverlays(f);
  glFinish();
  return impl_->readBack();
}

std::optional<Eigen::Vector2d> Renderer::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector4d clip = impl_->projection * impl_->view_matrix * world.homogeneous();
  if (clip.w() <= 0.0) return std::nullopt;
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  return Eigen::Vector2d((ndc.x() + 1.0) * 0.5 * impl_->width,
                         (1.0 - ndc.y()) * 0.5 * impl_->height);
}

Eigen::Vector3f Renderer::heightColour(double z, double low, double high) {
  // Low green through olive to light brown (a topographic ramp), over the terrain's range.
  const float s =
      high > low ? static_cast<float>(std::clamp((z - low) / (high - low), 0.0, 1.0)) : 0.3f;
  const Eigen::Vector3f a(0.30f, 0.55f, 0.25f), b(0.60f, 0.62f, 0.35f), c(0.80f, 0.70f, 0.52f);
  return s < 0.5f ? Eigen::Vector3f(a + 2.0f * s * (b - a))
                  : Eigen::Vector3f(b + (2.0f * s - 1.0f) * (c - b));
}
Eigen::Vector3f Renderer::mudColour() { return {0.36f, 0.24f, 0.13f}; }
Eigen::Vector3f Renderer::unmappedColour() { return {0.95f, 0.45f, 0.05f}; }

}  // namespace walkex::render
