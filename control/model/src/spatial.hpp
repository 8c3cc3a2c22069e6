// Internal spatial-algebra kernels on 6-vectors [linear; angular] (Featherstone's ×, ×*, I·v
// with the linear part first). Inline: they are the inner loops of every algorithm.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products are defined here

#include "walkex/model/data.hpp"

namespace walkex::model::detail {

inline Eigen::Vector3d lin(const Vector6d& x) { return x.head<3>(); }
inline Eigen::Vector3d ang(const Vector6d& x) { return x.tail<3>(); }

/// Motion cross product v ×m m.
inline Vector6d motionCross(const Vector6d& v, const Vector6d& m) {
  Vector6d r;
  r.head<3>() = ang(v).cross(lin(m)) + lin(v).cross(ang(m));
  r.tail<3>() = ang(v).cross(ang(m));
  return r;
}

/// Force cross product v ×* f.
inline Vector6d forceCross(const Vector6d& v, const Vector6d& f) {
  Vector6d r;
  r.head<3>() = ang(v).cross(lin(f));
  r.tail<3>() = ang(v).cross(ang(f)) + lin(v).cross(lin(f));
  return r;
}

/// Spatial inertia times motion: momentum (force-like) about O.
inline Vector6d applyInertia(const SpatialInertia& Y, const Vector6d& v) {
  Vector6d f;
  f.head<3>() = Y.m * lin(v) - Y.h.cross(ang(v));
  f.tail<3>() = Y.I * ang(v) + Y.h.cross(lin(v));
  return f;
}

inline void addInertia(SpatialInertia& a, const SpatialInertia& b) {
  a.m += b.m;
  a.h += b.h;
  a.I += b.I;
}

/// Composite inertias of every subtree into data.Yc (children come after parents).
inline void compositeInertias(const Model& model, Data& data) {
  const int n = model.nBodies();
  for (int i = 0; i < n; ++i) data.Yc[i] = data.Y[i];
  for (int i = n - 1; i > 0; --i) addInertia(data.Yc[model.bodies()[i].parent], data.Yc[i]);
}

}  // namespace walkex::model::detail
