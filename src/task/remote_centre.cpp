#include "holotrack/task/remote_centre.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "holotrack/error.hpp"

namespace holotrack::task {

Eigen::Vector3d RemoteCentre::axis_in_frame() const {
  return (shaft_end.offset_in_frame_m - shaft_start.offset_in_frame_m).normalized();
}

Eigen::Vector3d RemoteCentre::normal_in_frame(int i) const {
  const Eigen::Vector3d s = axis_in_frame();
  const Eigen::Vector3d n1 = s.unitOrthogonal();
  return i == 0 ? n1 : Eigen::Vector3d(s.cross(n1));
}

void validate(const RemoteCentre& rcm, const std::string& source) {
  const std::string key = "remote_centre";
  if (rcm.shaft_start.frame != rcm.shaft_end.frame)
    throw Error({source, 0, key + ".shaft_end"}, "expected both shaft points on one link (a rigid tool), got frames " +
                                                     std::to_string(rcm.shaft_start.frame) + " and " +
                                                     std::to_string(rcm.shaft_end.frame));
  if (rcm.frame() < RemoteCentre::rows + 1)
    throw Error({source, 0, key},
                "expected the shaft on frame 3 or later (its 2 rows need m < b, thesis 2.5), got frame " +
                    std::to_string(rcm.frame()));
  if (!rcm.shaft_start.offset_in_frame_m.allFinite() || !rcm.shaft_end.offset_in_frame_m.allFinite() ||
      !rcm.trocar_m.allFinite())
    throw Error({source, 0, key}, "NaN or infinite value");
  const double length = (rcm.shaft_end.offset_in_frame_m - rcm.shaft_start.offset_in_frame_m).norm();
  if (!(length >= 1e-3))
    throw Error({source, 0, key + ".shaft_end"},
                "expected a shaft at least 1 mm long, got " + std::to_string(1e3 * length) + " mm");
}

}  // namespace holotrack::task
