#include "walkex/plan/constraints/leg_frames.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "walkex/interface/reference.hpp"
#include "walkex/model/so3.hpp"

namespace walkex::plan {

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

}  // namespace walkex::plan
