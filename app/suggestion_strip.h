// The suggestions under the pose: one thumbnail per bone flip, seen from the orbit view's angle (from the drawn
// viewpoint every flip looks the same). Each is the best pose with that bone flipped (solve/pose_search.h): the
// flipped bone is bright green with its name underneath, any other bone that turns with it (because the plain
// flip would break a limit, or rank far lower) pale green; a thumbnail is dark grey when even its best pose breaks
// the joint limits. A click adopts exactly the pose shown. Bones drawn at full length (in the picture plane) have
// no flip to show.
#pragma once

#include <QWidget>
#include <vector>

#include "keysketch/shot/shot.h"
#include "pose_painter.h"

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
  const std::vector<Eigen::Vector3d>& JointsOf(int i) const { return thumbnails_[i].joints; }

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
    std::vector<int> also_changed;
    std::vector<Eigen::Vector3d> joints;
  };
  int Columns(int width) const;

  const Skeleton* skeleton_ = nullptr;
  std::vector<Thumbnail> thumbnails_;
  std::vector<Eigen::Vector3d> frame_;  // all suggestions share one framing: the best pose's
  PoseStyle style_;
};

}  // namespace keysketch::app
