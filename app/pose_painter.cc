#include "pose_painter.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace keysketch::app {

namespace {

// The view: an orthographic projection turned by the style's yaw and pitch, fitted to the framing joints' box.
// Gives (x, y) in pixels and z as depth over the box's size, about [−0.5, 0.5], larger nearer the viewer.
struct Projection {
  Eigen::Matrix3d view;
  Eigen::Vector3d centre, lo;
  double size = 1, scale = 1;
  QPointF middle;

  Projection(const QRectF& area, const PoseStyle& style, const std::vector<Eigen::Vector3d>& frame) {
    const double to_rad = M_PI / 180;
    view = (Eigen::AngleAxisd(style.pitch_deg * to_rad, Eigen::Vector3d::UnitX()) *
            Eigen::AngleAxisd(style.yaw_deg * to_rad, Eigen::Vector3d::UnitY()))
               .toRotationMatrix();
    // Framing: centre and size of the (frame) joints, from every view alike, so turning does not zoom.
    lo = frame[0];
    Eigen::Vector3d hi = frame[0];
    for (const Eigen::Vector3d& p : frame) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    centre = (lo + hi) / 2;
    // The largest extent, not the diagonal: the figure fills the view; a turn can push a limb past the edge a little.
    size = std::max((hi - lo).maxCoeff(), 1e-9);
    scale = 0.92 * std::min(area.width(), area.height()) / size;
    middle = area.center();
  }
  Eigen::Vector3d operator()(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d v = view * (p - centre);
    return Eigen::Vector3d(middle.x() + scale * v.x(), middle.y() - scale * v.y(), v.z() / size);
  }
};

QPointF Point(const Eigen::Vector3d& p) { return {p.x(), p.y()}; }

void PaintGrid(QPainter& painter, const Projection& project) {
  const double floor_y = project.lo.y();
  const double step = project.size / 8;
  const Eigen::Vector3d& c = project.centre;
  painter.setPen(QPen(QColor(160, 165, 175), 1));
  for (int i = -6; i <= 6; ++i) {
    painter.drawLine(Point(project({c.x() + i * step, floor_y, c.z() - 6 * step})),
                     Point(project({c.x() + i * step, floor_y, c.z() + 6 * step})));
    painter.drawLine(Point(project({c.x() - 6 * step, floor_y, c.z() + i * step})),
                     Point(project({c.x() + 6 * step, floor_y, c.z() + i * step})));
  }
}

// Left warm, right cool, centre grey; nearer is lighter.
QColor SideColour(int side, double near) {
  const double hue = side < 0 ? 0.03 : side > 0 ? 0.58 : 0.12;
  const double sat = side != 0 ? 0.75 : 0.15;
  return QColor::fromHsvF(hue, sat, 0.35 + 0.6 * std::clamp(near, 0.0, 1.0));
}

// The mesh's triangles back to front, each lit by how squarely it faces the viewer; else the rig's bones.
void PaintCharacter(QPainter& painter, const Projection& project, const retarget::PosedCharacter& character) {
  if (character.triangles && !character.vertices.empty()) {
    std::vector<Eigen::Vector3d> p(character.vertices.size());
    for (size_t v = 0; v < p.size(); ++v) p[v] = project(character.vertices[v]);
    const std::vector<std::array<int, 3>>& triangles = *character.triangles;
    std::vector<std::pair<double, int>> order;
    order.reserve(triangles.size());
    for (size_t t = 0; t < triangles.size(); ++t) {
      const auto& [a, b, c] = triangles[t];
      order.emplace_back(p[a].z() + p[b].z() + p[c].z(), static_cast<int>(t));
    }
    std::sort(order.begin(), order.end());  // far first
    // Without antialiasing: four times faster on a game character's mesh, and no seams between its triangles.
    const bool antialiased = painter.testRenderHint(QPainter::Antialiasing);
    painter.setRenderHint(QPainter::Antialiasing, false);
    painter.setPen(Qt::NoPen);
    for (const auto& [depth, t] : order) {
      const auto& [a, b, c] = triangles[t];
      // Facing from the screen-space normal: |n.z| of the projected triangle over its 3D area.
      const Eigen::Vector3d n =
          (character.vertices[b] - character.vertices[a]).cross(character.vertices[c] - character.vertices[a]);
      const Eigen::Vector3d m = project.view * n;
      const double facing = n.norm() > 0 ? std::abs(m.z()) / n.norm() : 0;
      painter.setBrush(QColor::fromHsvF(0.08, 0.18, 0.3 + 0.6 * facing));
      const QPointF corners[3] = {Point(p[a]), Point(p[b]), Point(p[c])};
      painter.drawPolygon(corners, 3);
    }
    painter.setBrush(Qt::NoBrush);
    painter.setRenderHint(QPainter::Antialiasing, antialiased);
    return;
  }
  std::vector<const retarget::PosedCharacter::Bone*> order;
  for (const auto& bone : character.bones) order.push_back(&bone);
  auto depth = [&](const retarget::PosedCharacter::Bone* b) { return project(b->from).z() + project(b->to).z(); };
  std::sort(order.begin(), order.end(), [&](auto* a, auto* b) { return depth(a) < depth(b); });
  for (const retarget::PosedCharacter::Bone* bone : order) {
    const double near = 0.5 + depth(bone);
    painter.setPen(
        QPen(SideColour(bone->side, near), 6 * (0.7 + 0.6 * std::clamp(near, 0.0, 1.0)), Qt::SolidLine, Qt::RoundCap));
    painter.drawLine(Point(project(bone->from)), Point(project(bone->to)));
    painter.setBrush(QColor(230, 230, 230));
    painter.setPen(Qt::NoPen);
    painter.drawEllipse(Point(project(bone->to)), 2.5, 2.5);
    painter.setBrush(Qt::NoBrush);
  }
}

}  // namespace

void PaintPose(QPainter& painter, const QRectF& area, const Skeleton& skeleton,
               const std::vector<Eigen::Vector3d>& joints, const PoseStyle& style,
               const std::vector<Eigen::Vector3d>* frame_joints, const retarget::PosedCharacter* character) {
  if (joints.empty()) return;
  const Projection project(area, style, frame_joints ? *frame_joints : joints);
  if (style.grid) PaintGrid(painter, project);
  if (character) PaintCharacter(painter, project, *character);
  const double line_width = character ? 1.5 : style.line_width;  // the stick figure inside the character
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
    } else if (std::find(style.also_changed.begin(), style.also_changed.end(), b) != style.also_changed.end()) {
      colour = QColor(170, 235, 170);
    } else if (style.greyed) {
      colour = QColor::fromHsvF(0, 0, 0.25 + 0.15 * near);
    } else {
      const std::string& name = skeleton.bones[b].name;
      colour = SideColour(name.rfind("l_", 0) == 0 ? -1 : name.rfind("r_", 0) == 0 ? 1 : 0, near);
    }
    painter.setPen(QPen(colour, line_width * (0.7 + 0.6 * near), Qt::SolidLine, Qt::RoundCap));
    painter.drawLine(Point(a), Point(c));
  }
}

}  // namespace keysketch::app
