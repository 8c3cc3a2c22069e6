#include "walkex/model/model.hpp"

#include <stdexcept>

namespace walkex::model {

double Model::wheelRadius() const {
  if (wheel_radius_.empty()) throw std::logic_error(name_ + ": the model has no wheels");
  double sum = 0.0;
  for (double r : wheel_radius_) sum += r;
  return sum / static_cast<double>(wheel_radius_.size());
}
namespace {

template <typename T>
int findByName(const std::vector<T>& items, std::string_view name) {
  for (size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<int>(i);
  return -1;
}

template <typename T>
int requireByName(const std::vector<T>& items, std::string_view name, const char* what,
                  const std::string& model) {
  const int i = findByName(items, name);
  if (i < 0)
    throw std::out_of_range(std::string("model '") + model + "' has no " + what + " named '" +
                            std::string(name) + "'");
  return i;
}

}  // namespace

int Model::jointId(std::string_view name) const {
  return requireByName(joints_, name, "joint", name_);
}
int Model::frameId(std::string_view name) const {
  return requireByName(frames_, name, "frame", name_);
}
int Model::bodyId(std::string_view name) const {
  return requireByName(bodies_, name, "body", name_);
}
bool Model::hasJoint(std::string_view name) const { return findByName(joints_, name) >= 0; }
bool Model::hasFrame(std::string_view name) const { return findByName(frames_, name) >= 0; }

}  // namespace walkex::model
