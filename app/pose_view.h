// A view of the current 3D pose: from the drawn viewpoint, or an orbit view the user turns by dragging, with a
// ground grid.
#pragma once

#include <QWidget>
#include <optional>
#include <vector>

#include "pose_painter.h"

namespace keysketch::app {

class PoseView : public QWidget {
  Q_OBJECT

 public:
  PoseView(const Skeleton* skeleton, bool orbit, QWidget* parent = nullptr);

  void SetSkeleton(const Skeleton* skeleton);
  // The pose to show and the joints that set the framing (the pose itself, or the keys around it while playing).
  void SetPose(std::vector<Eigen::Vector3d> joints, std::vector<Eigen::Vector3d> frame_joints);
  // The user's character in the same pose, drawn under a thin stick figure; nullopt: the stick figure alone.
  void SetCharacter(std::optional<retarget::PosedCharacter> character);
  const std::optional<retarget::PosedCharacter>& character() const { return character_; }
  const std::vector<Eigen::Vector3d>& joints() const { return joints_; }
  const std::vector<Eigen::Vector3d>& frame_joints() const { return frame_joints_; }
  const PoseStyle& style() const { return style_; }
  // The orbit view's angles (a project's saved view); no turned() signal.
  void SetAngles(double yaw_deg, double pitch_deg);
  void SetTitle(const QString& title);

  QSize sizeHint() const override { return {300, 300}; }

 signals:
  void turned(double yaw_deg, double pitch_deg);  // by the user, while dragging

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;

 private:
  const Skeleton* skeleton_;
  bool orbit_;
  PoseStyle style_;
  QString title_;
  std::vector<Eigen::Vector3d> joints_, frame_joints_;
  std::optional<retarget::PosedCharacter> character_;
  QPointF last_;
};

}  // namespace keysketch::app
