#include "output.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace walkex::harness {

void writeAtomically(const std::string& path, const std::string& text) {
  {
    std::ofstream o(path + ".tmp");
    o << text;
    if (!o) throw std::runtime_error(path + ": write failed");
  }
  std::filesystem::rename(path + ".tmp", path);
}

Eigen::Vector3d rollPitchYaw(const Eigen::Matrix3d& R) {
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
          std::atan2(R(1, 0), R(0, 0))};
}

Eigen::Vector3d baseRollPitchYaw(const Eigen::VectorXd& q) {
  return rollPitchYaw(model::baseQuaternion(q).normalized().toRotationMatrix());
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k =
      std::min(v.size() - 1,
               static_cast<size_t>(std::ceil(p * static_cast<double>(v.size()))) - (p > 0 ? 1 : 0));
  return v[k];
}

std::string markupEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\n':
        out += "&#10;";
        break;
      default:
        // XML 1.0 forbids most control characters (a crash's stderr may hold them).
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t')
          out += '?';
        else
          out += c;
    }
  }
  return out;
}

}  // namespace walkex::harness
