#include "pose_view.h"

#include <QMouseEvent>
#include <algorithm>
#include <cmath>

#include "keysketch/io/project_file.h"

namespace keysketch::app {

PoseView::PoseView(const Skeleton* skeleton, bool orbit, QWidget* parent)
    : QWidget(parent), skeleton_(skeleton), orbit_(orbit) {
  setMinimumSize(180, 180);
  if (orbit_) {
    const io::Project defaults;
    style_.yaw_deg = defaults.orbit_yaw_deg;
    style_.pitch_deg = defaults.orbit_pitch_deg;
    style_.grid = true;
    setCursor(Qt::OpenHandCursor);
    setToolTip(tr("Drag to turn the view"));
  }
}

void PoseView::SetSkeleton(const Skeleton* skeleton) {
  skeleton_ = skeleton;
  update();
}

void PoseView::SetPose(std::vector<Eigen::Vector3d> joints, std::vector<Eigen::Vector3d> frame_joints) {
  joints_ = std::move(joints);
  frame_joints_ = std::move(frame_joints);
  update();
}

void PoseView::SetCharacter(std::optional<retarget::PosedCharacter> character) {
  character_ = std::move(character);
  update();
}

void PoseView::SetAngles(double yaw_deg, double pitch_deg) {
  if (style_.yaw_deg == yaw_deg && style_.pitch_deg == pitch_deg) return;
  style_.yaw_deg = yaw_deg;
  style_.pitch_deg = pitch_deg;
  update();
}

void PoseView::SetTitle(const QString& title) {
  title_ = title;
  update();
}

void PoseView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.fillRect(rect(), QColor(0x2b, 0x2d, 0x33));
  if (skeleton_ && !joints_.empty()) {
    PaintPose(painter, QRectF(rect()).adjusted(8, 24, -8, -8), *skeleton_, joints_, style_,
              frame_joints_.empty() ? nullptr : &frame_joints_, character_ ? &*character_ : nullptr);
  } else {
    painter.setPen(QColor(150, 150, 150));
    painter.drawText(rect(), Qt::AlignCenter, tr("No pose yet"));
  }
  painter.setPen(QColor(200, 200, 200));
  painter.drawText(QRectF(rect()).adjusted(8, 4, -8, 0), Qt::AlignTop | Qt::AlignLeft, title_);
}

void PoseView::mousePressEvent(QMouseEvent* event) { last_ = event->position(); }

void PoseView::mouseMoveEvent(QMouseEvent* event) {
  if (!orbit_ || !(event->buttons() & Qt::LeftButton)) return;
  const QPointF d = event->position() - last_;
  last_ = event->position();
  style_.yaw_deg = std::remainder(style_.yaw_deg + 0.5 * d.x(), 360.0);  // in [-180, 180], as saved
  style_.pitch_deg = std::clamp(style_.pitch_deg + 0.5 * d.y(), -89.0, 89.0);
  emit turned(style_.yaw_deg, style_.pitch_deg);
  update();
}

}  // namespace keysketch::app
