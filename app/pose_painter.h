// Drawing a 3D pose with QPainter: an orthographic view turned by yaw and pitch, bones sorted back to front and
// shaded by depth (nearer bones brighter and wider), an optional ground grid, one bone highlighted; and the user's
// character in the same view, its skinned mesh shaded flat, or its bones when it has none.
#pragma once

#include <Eigen/Core>
#include <QPainter>
#include <QRectF>
#include <vector>

#include "keysketch/core/skeleton.h"
#include "keysketch/retarget/character_pose.h"

namespace keysketch::app {

struct PoseStyle {
  double yaw_deg = 0;             // turn about the vertical axis (0: the drawn viewpoint)
  double pitch_deg = 0;           // tilt, positive looks down on the figure
  bool grid = false;              // a ground grid under the lowest joint
  int highlight_bone = -1;        // drawn bright green
  std::vector<int> also_changed;  // drawn pale green: bones that turn with the highlighted one
  bool greyed = false;            // a pose outside the joint limits: dark grey
  double line_width = 4;
};

// Draws joints (template units: x right, y up, z toward the viewer) fitted into `area`. `frame_joints`, when
// given, sets the fit (centre and size) instead, so that several poses share one framing. `character`, when
// given, is drawn in the same view under a thin stick figure.
void PaintPose(QPainter& painter, const QRectF& area, const Skeleton& skeleton,
               const std::vector<Eigen::Vector3d>& joints, const PoseStyle& style,
               const std::vector<Eigen::Vector3d>* frame_joints = nullptr,
               const retarget::PosedCharacter* character = nullptr);

}  // namespace keysketch::app
