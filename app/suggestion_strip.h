// The suggestions under the pose: one thumbnail per single-bone flip of the current best pose, seen from the
// orbit view's angle (from the drawn viewpoint every flip looks the same). The flipped bone is bright green with
// its name underneath; a flip outside the joint limits is dark grey. A click adopts the flip.
#pragma once

#include <QWidget>
#include <vector>

#include "pose_painter.h"
#include "project_evaluation.h"

namespace keysketch::app {

class SuggestionStrip : public QWidget {
  Q_OBJECT

 public:
  explicit SuggestionStrip(QWidget* parent = nullptr);

  // The flips of `result` (none when it is not posed), drawn with the view angles of `style`.
  void SetSuggestions(const Skeleton* skeleton, const KeyframeResult* result, const BonePins& pins,
                      const PoseStyle& style);
  void SetViewAngles(double yaw_deg, double pitch_deg);
  int count() const { return static_cast<int>(thumbnails_.size()); }
  // The thumbnail rectangle of suggestion i, and its flipped bone (tests click there).
  QRect ThumbnailRect(int i) const;
  int BoneOf(int i) const { return thumbnails_[i].bone; }

  QSize sizeHint() const override;
  bool hasHeightForWidth() const override { return true; }
  int heightForWidth(int width) const override;

 signals:
  void flipChosen(int bone);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;

 private:
  struct Thumbnail {
    int bone;
    bool within_limits;
    bool pinned;
    std::vector<Eigen::Vector3d> joints;
  };
  int Columns(int width) const;

  const Skeleton* skeleton_ = nullptr;
  std::vector<Thumbnail> thumbnails_;
  std::vector<Eigen::Vector3d> frame_;  // all suggestions share one framing: the best pose's
  PoseStyle style_;
};

}  // namespace keysketch::app
