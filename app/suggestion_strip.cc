#include "suggestion_strip.h"

#include <QMouseEvent>
#include <cmath>

#include "keysketch/solve/reconstruction.h"

namespace keysketch::app {
namespace {
constexpr int kThumbW = 104, kThumbH = 120, kGap = 6;
}

SuggestionStrip::SuggestionStrip(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Preferred);
  setMinimumHeight(kThumbH + 2 * kGap);
}

void SuggestionStrip::SetSuggestions(const Skeleton* skeleton, const KeyframeResult* result, const BonePins& pins,
                                     const PoseStyle& style) {
  skeleton_ = skeleton;
  style_ = style;
  style_.grid = false;
  style_.line_width = 2.5;
  thumbnails_.clear();
  frame_.clear();
  if (result && result->posed) {
    const Keyframe& k = result->keyframe;
    frame_ = result->chosen;
    const std::vector<Eigen::Vector3d> bones = BoneVectors(k.reconstruction, *skeleton, k.search.best.signs);
    for (const FlipSuggestion& flip : k.search.flips) {
      // A bone drawn at full length lies in the picture plane: flipping it changes nothing, so it gets no thumbnail.
      if (std::abs(bones[flip.bone].z()) <= 1e-9 * bones[flip.bone].norm()) continue;
      std::vector<int> also_changed;
      const std::vector<Eigen::Vector3d> flipped = BoneVectors(k.reconstruction, *skeleton, flip.pose.signs);
      for (int b = 0; b < skeleton->bone_count(); ++b) {
        if (b != flip.bone && (flipped[b] - bones[b]).norm() > 1e-9 * bones[b].norm()) also_changed.push_back(b);
      }
      thumbnails_.push_back({flip.bone, flip.pose.within_limits, !pins.empty() && pins[flip.bone] != Pin::kFree,
                             std::move(also_changed), JointPositions(k.reconstruction, *skeleton, flip.pose.signs)});
    }
  }
  updateGeometry();
  update();
}

void SuggestionStrip::SetViewAngles(double yaw_deg, double pitch_deg) {
  style_.yaw_deg = yaw_deg;
  style_.pitch_deg = pitch_deg;
  update();
}

int SuggestionStrip::Columns(int width) const { return std::max(1, (width - kGap) / (kThumbW + kGap)); }

QRect SuggestionStrip::ThumbnailRect(int i) const {
  const int columns = Columns(width());
  return {kGap + (i % columns) * (kThumbW + kGap), kGap + (i / columns) * (kThumbH + kGap), kThumbW, kThumbH};
}

int SuggestionStrip::heightForWidth(int width) const {
  const int rows = (count() + Columns(width) - 1) / Columns(width);
  return std::max(1, rows) * (kThumbH + kGap) + kGap;
}

QSize SuggestionStrip::sizeHint() const {
  return {7 * (kThumbW + kGap) + kGap, heightForWidth(7 * (kThumbW + kGap) + kGap)};
}

void SuggestionStrip::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.fillRect(rect(), palette().window());
  if (thumbnails_.empty()) {
    painter.setPen(palette().color(QPalette::PlaceholderText));
    painter.drawText(rect(), Qt::AlignCenter, tr("Suggestions appear here once the figure is complete"));
    return;
  }
  for (int i = 0; i < count(); ++i) {
    const Thumbnail& t = thumbnails_[i];
    const QRect r = ThumbnailRect(i);
    painter.fillRect(r, t.within_limits ? QColor(0x2b, 0x2d, 0x33) : QColor(0x18, 0x18, 0x1a));
    PoseStyle style = style_;
    style.highlight_bone = t.bone;
    style.also_changed = t.also_changed;
    style.greyed = !t.within_limits;
    PaintPose(painter, QRectF(r).adjusted(4, 4, -4, -20), *skeleton_, t.joints, style, &frame_);
    painter.setPen(t.within_limits ? QColor(220, 220, 220) : QColor(120, 120, 120));
    QFont font = painter.font();
    font.setPointSizeF(8);
    painter.setFont(font);
    painter.drawText(
        QRectF(r).adjusted(2, 0, -2, -3), Qt::AlignBottom | Qt::AlignHCenter,
        QString::fromStdString(skeleton_->bones[t.bone].name) + (t.pinned ? QStringLiteral(" •") : QString()));
  }
}

void SuggestionStrip::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return;
  for (int i = 0; i < count(); ++i) {
    if (ThumbnailRect(i).contains(event->position().toPoint())) {
      emit flipChosen(thumbnails_[i].bone);
      return;
    }
  }
}

}  // namespace keysketch::app
