#include "drawn_joints_json.h"

#include "keysketch/core/limits.h"

namespace keysketch::io {

bool ReadDrawnJoints(JsonReader& r, const nlohmann::json& object, const std::string& place, int max_joints,
                     std::vector<Eigen::Vector2d>* out) {
  const nlohmann::json* joints = r.Member(object, place, "joints", true);
  if (!joints || !r.Array(*joints, place + "/joints")) return false;
  if (joints->size() > static_cast<size_t>(max_joints)) {
    return r.Fail(place + "/joints", std::to_string(joints->size()) + " joints; at most " + std::to_string(max_joints));
  }
  for (size_t i = 0; i < joints->size(); ++i) {
    const std::string p = place + "/joints/" + std::to_string(i);
    const nlohmann::json& xy = (*joints)[i];
    if (!r.Array(xy, p)) return false;
    if (xy.size() != 2) return r.Fail(p, "expected [x, y]");
    double x, y;
    if (!r.NumberWithin(xy[0], p + "/0", kMaxDrawnCoordinate, "a drawn coordinate (pixels)", &x) ||
        !r.NumberWithin(xy[1], p + "/1", kMaxDrawnCoordinate, "a drawn coordinate (pixels)", &y)) {
      return false;
    }
    out->emplace_back(x, y);
  }
  return true;
}

}  // namespace keysketch::io
