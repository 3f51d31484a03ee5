#include "pose_painter.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace keysketch::app {

void PaintPose(QPainter& painter, const QRectF& area, const Skeleton& skeleton,
               const std::vector<Eigen::Vector3d>& joints, const PoseStyle& style,
               const std::vector<Eigen::Vector3d>* frame_joints) {
  if (joints.empty()) return;
  const double to_rad = M_PI / 180;
  const Eigen::Matrix3d view = (Eigen::AngleAxisd(style.pitch_deg * to_rad, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(style.yaw_deg * to_rad, Eigen::Vector3d::UnitY()))
                                   .toRotationMatrix();
  // Framing: centre and size of the (frame) joints, from every view alike, so turning does not zoom.
  const std::vector<Eigen::Vector3d>& frame = frame_joints ? *frame_joints : joints;
  Eigen::Vector3d lo = frame[0], hi = frame[0];
  for (const Eigen::Vector3d& p : frame) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3d centre = (lo + hi) / 2;
  const double size = std::max((hi - lo).norm(), 1e-9);
  const double s = 0.9 * std::min(area.width(), area.height()) / size;
  auto project = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d v = view * (p - centre);
    return Eigen::Vector3d(area.center().x() + s * v.x(), area.center().y() - s * v.y(), v.z() / size);
  };
  if (style.grid) {
    const double floor_y = lo.y();
    const double step = size / 8;
    painter.setPen(QPen(QColor(160, 165, 175), 1));
    for (int i = -6; i <= 6; ++i) {
      const Eigen::Vector3d a = project({centre.x() + i * step, floor_y, centre.z() - 6 * step});
      const Eigen::Vector3d b = project({centre.x() + i * step, floor_y, centre.z() + 6 * step});
      const Eigen::Vector3d c = project({centre.x() - 6 * step, floor_y, centre.z() + i * step});
      const Eigen::Vector3d d = project({centre.x() + 6 * step, floor_y, centre.z() + i * step});
      painter.drawLine(QPointF(a.x(), a.y()), QPointF(b.x(), b.y()));
      painter.drawLine(QPointF(c.x(), c.y()), QPointF(d.x(), d.y()));
    }
  }
  std::vector<Eigen::Vector3d> p(joints.size());
  for (size_t j = 0; j < joints.size(); ++j) p[j] = project(joints[j]);
  std::vector<int> order(skeleton.bone_count());
  std::iota(order.begin(), order.end(), 0);
  auto depth = [&](int b) { return p[skeleton.bones[b].parent_joint].z() + p[skeleton.bones[b].child_joint].z(); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return depth(a) < depth(b); });  // far first
  for (int b : order) {
    const Eigen::Vector3d& a = p[skeleton.bones[b].parent_joint];
    const Eigen::Vector3d& c = p[skeleton.bones[b].child_joint];
    const double near = std::clamp(0.5 + depth(b), 0.0, 1.0);  // depth/size in about [−0.5, 0.5]
    QColor colour;
    if (b == style.highlight_bone) {
      colour = QColor(40, 230, 60);
    } else if (style.greyed) {
      colour = QColor::fromHsvF(0, 0, 0.25 + 0.15 * near);
    } else {
      // Left bones warm, right bones cool, centre grey; nearer is lighter.
      const std::string& name = skeleton.bones[b].name;
      const double hue = name.rfind("l_", 0) == 0 ? 0.03 : name.rfind("r_", 0) == 0 ? 0.58 : 0.12;
      const double sat = name.rfind("l_", 0) == 0 || name.rfind("r_", 0) == 0 ? 0.75 : 0.15;
      colour = QColor::fromHsvF(hue, sat, 0.35 + 0.6 * near);
    }
    painter.setPen(QPen(colour, style.line_width * (0.7 + 0.6 * near), Qt::SolidLine, Qt::RoundCap));
    painter.drawLine(QPointF(a.x(), a.y()), QPointF(c.x(), c.y()));
  }
}

}  // namespace keysketch::app
