#include "walkex/plan/constraints.hpp"

#include <algorithm>

#include "walkex/interface/reference.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::plan {

namespace {

/// The base's six coordinates and those of the joints on the way to `body`.
std::vector<int> supportColumns(const model::Model& model, int body) {
  std::vector<int> c = {0, 1, 2, 3, 4, 5};
  for (int j : model.bodies()[body].support) {
    const int u = model.bodies()[j].u_index;
    if (std::find(c.begin(), c.end(), u) == c.end()) c.push_back(u);
  }
  std::sort(c.begin(), c.end());
  return c;
}

}  // namespace

LegFrames::LegFrames(const model::Model& model) {
  for (int l = 0; l < 4; ++l) {
    const std::string leg = interface::kLegNames[l];
    const model::Frame& hub = model.frame(model.frameId(leg + "_WHEEL_CENTER"));
    hub_body[l] = hub.body;
    hub_offset[l] = hub.p_body_frame;
    const model::Joint& w = model.joint(model.jointId(leg + "_WHEEL"));
    wheel_body[l] = w.body;
    wheel_index[l] = w.u_index;
    wheel_axis[l] = model.body(w.body).axis;
    columns[l] = supportColumns(model, w.body);
    for (int c : supportColumns(model, hub.body))
      if (std::find(columns[l].begin(), columns[l].end(), c) == columns[l].end())
        columns[l].push_back(c);
  }
}

WheelContact::WheelContact(const Grid& grid, PlanKinematics& kin, const LegFrames& legs,
                           const terrain::HeightField& map, double radius,
                           std::array<double, 4> offset, const Gait& gait, double clearance,
                           double inset)
    : SampleConstraint("wheel_contact", grid, kin),
      legs_(legs),
      map_(map),
      radius_(radius),
      offset_(offset),
      gait_(gait),
      clearance_(clearance),
      inset_(inset) {}

void WheelContact::rowBounds(const Sample& s, Eigen::Ref<Eigen::VectorXd> lo,
                             Eigen::Ref<Eigen::VectorXd> hi) const {
  for (int l = 0; l < 4; ++l) {
    if (gait_.inSwing(l, s.t)) {
      lo[l] = offset_[l] + (gait_.inSwing(l, s.t, inset_) ? clearance_ : 0.0);
      hi[l] = nlp::kInfinity;
    } else {
      lo[l] = hi[l] = offset_[l];
    }
  }
}

void WheelContact::evaluateSample(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> g,
                                  Eigen::MatrixXd* Gx, Eigen::MatrixXd*) const {
  kin_.setState(x);
  Eigen::Matrix3Xd J(3, kin_.nx());
  Eigen::Vector3d p;
  for (int l = 0; l < 4; ++l) {
    kin_.point(legs_.hub_body[l], legs_.hub_offset[l], p, J);
    const Eigen::Vector3d n = map_.normal(p.x(), p.y());
    g[l] = p.z() - radius_ - map_.height(p.x(), p.y());
    if (Gx)
      Gx->row(l) =
          J.row(2) + (n.x() / n.z()) * J.row(0) + (n.y() / n.z()) * J.row(1);  // ∇h = −n_xy / n_z
  }
}

bool WheelContact::sampleHessian(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                 const Eigen::VectorXd&,
                                 const Eigen::Ref<const Eigen::VectorXd>& lambda,
                                 Eigen::MatrixXd& Hxx, Eigen::MatrixXd&, Eigen::MatrixXd&) const {
  kin_.setState(x);
  Eigen::Matrix3Xd J(3, kin_.nx());
  Eigen::Vector3d p;
  for (int l = 0; l < 4; ++l) {
    if (lambda[l] == 0.0) continue;
    kin_.point(legs_.hub_body[l], legs_.hub_offset[l], p, J);
    const Eigen::Vector3d n = map_.normal(p.x(), p.y());
    // g = p_z − h(p_x, p_y): the point's curvature along (−∇h, 1), and the map's own, h_xy.
    kin_.pointCurvature(legs_.hub_body[l], legs_.hub_offset[l],
                        lambda[l] * Eigen::Vector3d(n.x() / n.z(), n.y() / n.z(), 1.0), Hxx);
    const double twist = lambda[l] * map_.twist(p.x(), p.y());
    if (twist != 0.0)
      Hxx -= twist * (J.row(0).transpose() * J.row(1) + J.row(1).transpose() * J.row(0));
  }
  return true;
}

WheelRolling::WheelRolling(const Grid& grid, PlanKinematics& kin, const LegFrames& legs,
                           double radius, const Gait& gait, bool side_slip)
    : SampleConstraint("wheel_rolling", grid, kin),
      legs_(legs),
      radius_(radius),
      gait_(gait),
      side_slip_(side_slip) {}

void WheelRolling::rowBounds(const Sample& s, Eigen::Ref<Eigen::VectorXd> lo,
                             Eigen::Ref<Eigen::VectorXd> hi) const {
  for (int l = 0; l < 4; ++l) {
    const double b = gait_.inSwing(l, s.t) ? nlp::kInfinity : 0.0;  // a lifted wheel need not roll
    lo.segment<2>(2 * l).setConstant(-b);
    hi.segment<2>(2 * l).setConstant(b);
    if (!side_slip_) {
      lo[2 * l] = -nlp::kInfinity;
      hi[2 * l] = nlp::kInfinity;
    }
  }
}

void WheelRolling::evaluateSample(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& xd, Eigen::Ref<Eigen::VectorXd> g,
                                  Eigen::MatrixXd* Gx, Eigen::MatrixXd* Gxd) const {
  kin_.setState(x);
  const int nx = kin_.nx();
  Eigen::Matrix3Xd J(3, nx), dv(3, nx), da(3, nx);
  Eigen::Vector3d p, v, a;
  const Eigen::Matrix3d Ph = Eigen::Vector3d(1, 1, 0).asDiagonal();
  for (int l = 0; l < 4; ++l) {
    kin_.point(legs_.hub_body[l], legs_.hub_offset[l], p, J);
    kin_.pointVelocity(legs_.hub_body[l], legs_.hub_offset[l], xd, v, dv);
    kin_.direction(legs_.wheel_body[l], legs_.wheel_axis[l], a, da);
    const Eigen::Vector3d ah = Ph * a;
    const double len = ah.norm();
    const Eigen::Vector3d e = ah / len;  // the axle, horizontal
    const Eigen::Vector3d f =
        e.cross(Eigen::Vector3d::UnitZ());  // rolling direction for a positive spin
    const double w = xd[legs_.wheel_index[l]];
    g[2 * l] = e.dot(v);
    g[2 * l + 1] = f.dot(v) - radius_ * w;
    if (!Gx) continue;
    const Eigen::Matrix3Xd de = (Eigen::Matrix3d::Identity() - e * e.transpose()) * Ph * da / len;
    const Eigen::Matrix3Xd df = -model::skew(Eigen::Vector3d::UnitZ()) * de;
    Gx->row(2 * l) = v.transpose() * de + e.transpose() * dv;
    Gx->row(2 * l + 1) = v.transpose() * df + f.transpose() * dv;
    Gxd->row(2 * l) = e.transpose() * J;
    Gxd->row(2 * l + 1) = f.transpose() * J;
    (*Gxd)(2 * l + 1, legs_.wheel_index[l]) -= radius_;
  }
}

bool WheelRolling::sampleHessian(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                 const Eigen::VectorXd& xd,
                                 const Eigen::Ref<const Eigen::VectorXd>& lambda,
                                 Eigen::MatrixXd& Hxx, Eigen::MatrixXd& Hxv,
                                 Eigen::MatrixXd&) const {
  // The two rows' weighted sum is (K e)ᵀ v with K = λ₀ I + λ₁ M and f = M e = e × z (the spin
  // term is linear): with e = N(u), u = P_h a, N(u) = u/|u|,
  //   ∂²/∂x² = Σ_c (Kᵀv)_c ∂²e_c + ∂eᵀ Kᵀ ∂v + ∂vᵀ K ∂e + Σ_c (K e)_c ∂²v_c,
  //   ∂²/∂x∂ẋ = ∂eᵀ Kᵀ J + ∂²((K e)ᵀ p)/∂x², and nothing in ẋ alone;
  // ∂²e is the normalisation's second derivative on ∂u = P_h ∂a plus ∂N on P_h ∂²a.
  kin_.setState(x);
  const int nx = kin_.nx();
  Eigen::Matrix3Xd J(3, nx), dv(3, nx), da(3, nx);
  Eigen::Vector3d p, v, a;
  const Eigen::Matrix3d Ph = Eigen::Vector3d(1, 1, 0).asDiagonal();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  for (int l = 0; l < 4; ++l) {
    const double l0 = lambda[2 * l], l1 = lambda[2 * l + 1];
    if (l0 == 0.0 && l1 == 0.0) continue;
    const int hub = legs_.hub_body[l];
    kin_.point(hub, legs_.hub_offset[l], p, J);
    kin_.pointVelocity(hub, legs_.hub_offset[l], xd, v, dv);
    kin_.direction(legs_.wheel_body[l], legs_.wheel_axis[l], a, da);
    const Eigen::Vector3d u = Ph * a;
    const double len = u.norm();
    const Eigen::Vector3d e = u / len, f = e.cross(z);
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - e * e.transpose();
    const Eigen::Vector3d ke = l0 * e + l1 * f;           // K e
    const Eigen::Vector3d kv = l0 * v + l1 * z.cross(v);  // Kᵀ v (Mᵀ = [z]×)
    // The products on the leg's own columns (base and leg): the others are zero.
    const std::vector<int>& cols = legs_.columns[l];
    const int nc = static_cast<int>(cols.size());
    Eigen::Matrix3Xd du(3, nc), dvc(3, nc), Jc(3, nc);
    for (int c = 0; c < nc; ++c) {
      du.col(c) = Ph * da.col(cols[c]);
      dvc.col(c) = dv.col(cols[c]);
      Jc.col(c) = J.col(cols[c]);
    }
    const Eigen::Matrix3Xd kde =
        (l0 * Eigen::Matrix3d::Identity() - l1 * model::skew(z)) * P * du / len;  // K ∂e
    const Eigen::RowVectorXd ue = e.transpose() * du, up = (P * kv).transpose() * du;
    const Eigen::MatrixXd xx =
        kde.transpose() * dvc + dvc.transpose() * kde -
        (ue.transpose() * up + up.transpose() * ue + kv.dot(e) * (du.transpose() * P * du)) /
            (len * len);
    const Eigen::MatrixXd xv = kde.transpose() * Jc;
    for (int cb = 0; cb < nc; ++cb)
      for (int ca = 0; ca < nc; ++ca) {
        Hxx(cols[ca], cols[cb]) += xx(ca, cb);
        Hxv(cols[ca], cols[cb]) += xv(ca, cb);
      }
    kin_.directionCurvature(legs_.wheel_body[l], legs_.wheel_axis[l], Ph * P * kv / len, Hxx);
    kin_.pointVelocityCurvature(hub, legs_.hub_offset[l], xd, ke, Hxx);
    kin_.pointCurvature(hub, legs_.hub_offset[l], ke, Hxv);
  }
  return true;
}

SupportPolygon::SupportPolygon(const Grid& grid, PlanKinematics& kin, const LegFrames& legs,
                               double margin, const Gait& gait, double guard)
    : SampleConstraint("support_polygon", grid, kin),
      legs_(legs),
      margin_(margin),
      gait_(gait),
      guard_(guard) {}

int SupportPolygon::edges(double t, int* order) const {
  static constexpr int kCyclic[4] = {0, 2, 3, 1};  // LF → LH → RH → RF (legs are LF, RF, LH, RH)
  int n = 0;
  for (int leg : kCyclic)
    if (!gait_.inSwing(leg, t, -guard_)) order[n++] = leg;
  return n >= 3 ? n : 0;
}

void SupportPolygon::rowBounds(const Sample& s, Eigen::Ref<Eigen::VectorXd> lo,
                               Eigen::Ref<Eigen::VectorXd> hi) const {
  int order[4];
  const int n = edges(s.t, order);
  for (int k = 0; k < 4; ++k) {
    lo[k] =
        k < n ? margin_ : -nlp::kInfinity;  // a triangle has three edges: the fourth row is free
    hi[k] = nlp::kInfinity;
  }
}

void SupportPolygon::evaluateSample(const Sample& sample, const Eigen::VectorXd& x,
                                    const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> g,
                                    Eigen::MatrixXd* Gx, Eigen::MatrixXd*) const {
  kin_.setState(x);
  const int nx = kin_.nx();
  std::array<Eigen::Vector3d, 4> p;
  std::array<Eigen::Matrix3Xd, 4> J;
  for (int l = 0; l < 4; ++l) {
    J[l].resize(3, nx);
    kin_.point(legs_.hub_body[l], legs_.hub_offset[l], p[l], J[l]);
  }
  Eigen::Vector3d c;
  Eigen::Matrix3Xd Jc(3, nx);
  kin_.centerOfMass(c, Jc);
  int order[4];
  const int n = edges(sample.t, order);
  for (int k = 0; k < 4; ++k) {
    if (k >= n) {
      g[k] = 0.0;  // unused row (free)
      continue;
    }
    const int ia = order[k], ib = order[(k + 1) % n];
    const Eigen::Vector2d A = p[ia].head<2>(), B = p[ib].head<2>(), C = c.head<2>(), D = B - A;
    const double cross = D.x() * (C.y() - A.y()) - D.y() * (C.x() - A.x()), L = D.norm();
    g[k] = cross / L;
    if (!Gx) continue;
    const Eigen::RowVector2d dA(B.y() - C.y(), C.x() - B.x()), dB(C.y() - A.y(), -(C.x() - A.x())),
        dC(-D.y(), D.x());
    const Eigen::RowVector2d dLdB = D.transpose() / L;
    const Eigen::RowVector2d gA = dA / L + cross / (L * L) * dLdB,
                             gB = dB / L - cross / (L * L) * dLdB, gC = dC / L;
    Gx->row(k) = gA * J[ia].topRows<2>() + gB * J[ib].topRows<2>() + gC * Jc.topRows<2>();
  }
}

JointLimitsAlong::JointLimitsAlong(const Grid& grid, PlanKinematics& kin, double margin,
                                   const Eigen::VectorXd& x_start, bool at_nodes)
    : SampleConstraint("joint_limits", grid, kin) {
  if (!at_nodes) interiorOnly();
  for (const model::Joint& j : kin.model().joints()) {
    if (j.continuous) continue;
    index_.push_back(j.u_index);
    lower_.push_back(j.limits.lower + margin);
    upper_.push_back(j.limits.upper - margin);
    start_.push_back(x_start[j.u_index]);
  }
}

void JointLimitsAlong::rowBounds(const Sample& s, Eigen::Ref<Eigen::VectorXd> lo,
                                 Eigen::Ref<Eigen::VectorXd> hi) const {
  const bool start = s.node && s.k == 0 && s.t == 0.0;  // where the machine stands: as it stands
  for (size_t i = 0; i < index_.size(); ++i) {
    lo[i] = start ? std::min(lower_[i], start_[i]) : lower_[i];
    hi[i] = start ? std::max(upper_[i], start_[i]) : upper_[i];
  }
}

void JointLimitsAlong::evaluateSample(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                      const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> g,
                                      Eigen::MatrixXd* Gx, Eigen::MatrixXd*) const {
  for (size_t i = 0; i < index_.size(); ++i) {
    g[i] = x[index_[i]];
    if (Gx) (*Gx)(i, index_[i]) = 1.0;
  }
}

BaseClearance::BaseClearance(const Grid& grid, PlanKinematics& kin, const terrain::HeightField& map,
                             double min_height)
    : SampleConstraint("base_clearance", grid, kin), map_(map), min_height_(min_height) {}

void BaseClearance::rowBounds(const Sample&, Eigen::Ref<Eigen::VectorXd> lo,
                              Eigen::Ref<Eigen::VectorXd> hi) const {
  lo.setConstant(min_height_);
  hi.setConstant(nlp::kInfinity);
}

void BaseClearance::evaluateSample(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                   const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> g,
                                   Eigen::MatrixXd* Gx, Eigen::MatrixXd*) const {
  g[0] = x[2] - map_.height(x[0], x[1]);
  if (!Gx) return;
  const Eigen::Vector3d n = map_.normal(x[0], x[1]);  // ∇h = −n_xy / n_z
  (*Gx)(0, 0) = n.x() / n.z();
  (*Gx)(0, 1) = n.y() / n.z();
  (*Gx)(0, 2) = 1.0;
}

ShovelSpeed::ShovelSpeed(const Grid& grid, PlanKinematics& kin, double v_max)
    : SampleConstraint("shovel_speed", grid, kin), v_max_(v_max) {
  const model::Frame& f = kin.model().frame(kin.model().frameId("SHOVEL"));
  body_ = f.body;
  offset_ = f.p_body_frame;
  columns_ = supportColumns(kin.model(), body_);
}

void ShovelSpeed::rowBounds(const Sample&, Eigen::Ref<Eigen::VectorXd> lo,
                            Eigen::Ref<Eigen::VectorXd> hi) const {
  lo.setConstant(-nlp::kInfinity);
  hi.setConstant(v_max_ * v_max_);
}

void ShovelSpeed::evaluateSample(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                 const Eigen::VectorXd& xd, Eigen::Ref<Eigen::VectorXd> g,
                                 Eigen::MatrixXd* Gx, Eigen::MatrixXd* Gxd) const {
  kin_.setState(x);
  Eigen::Matrix3Xd J(3, kin_.nx()), dv(3, kin_.nx());
  Eigen::Vector3d p, v;
  kin_.point(body_, offset_, p, J);
  kin_.pointVelocity(body_, offset_, xd, v, dv);
  g[0] = v.squaredNorm();
  if (!Gx) return;
  Gx->row(0) = 2.0 * v.transpose() * dv;
  Gxd->row(0) = 2.0 * v.transpose() * J;
}

bool ShovelSpeed::sampleHessian(const Sample& /*sample*/, const Eigen::VectorXd& x,
                                const Eigen::VectorXd& xd,
                                const Eigen::Ref<const Eigen::VectorXd>& lambda,
                                Eigen::MatrixXd& Hxx, Eigen::MatrixXd& Hxv,
                                Eigen::MatrixXd& Hvv) const {
  // g = vᵀv: 2λ (∂vᵀ∂v + Σ v_c ∂²v_c), 2λ (∂vᵀ J + ∂²(vᵀp)/∂x²) and 2λ JᵀJ.
  const double w = 2.0 * lambda[0];
  if (w == 0.0) return true;
  kin_.setState(x);
  Eigen::Matrix3Xd J(3, kin_.nx()), dv(3, kin_.nx());
  Eigen::Vector3d p, v;
  kin_.point(body_, offset_, p, J);
  kin_.pointVelocity(body_, offset_, xd, v, dv);
  // The products on the shovel's own columns (base and arm): the others are zero.
  const int nc = static_cast<int>(columns_.size());
  Eigen::Matrix3Xd dvc(3, nc), Jc(3, nc);
  for (int c = 0; c < nc; ++c) {
    dvc.col(c) = dv.col(columns_[c]);
    Jc.col(c) = J.col(columns_[c]);
  }
  const Eigen::MatrixXd xx = w * dvc.transpose() * dvc, xv = w * dvc.transpose() * Jc,
                        vv = w * Jc.transpose() * Jc;
  for (int b = 0; b < nc; ++b)
    for (int a = 0; a < nc; ++a) {
      Hxx(columns_[a], columns_[b]) += xx(a, b);
      Hxv(columns_[a], columns_[b]) += xv(a, b);
      Hvv(columns_[a], columns_[b]) += vv(a, b);
    }
  kin_.pointVelocityCurvature(body_, offset_, xd, w * v, Hxx);
  kin_.pointCurvature(body_, offset_, w * v, Hxv);
  return true;
}

}  // namespace walkex::plan
