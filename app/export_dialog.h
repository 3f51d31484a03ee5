// File › Export animation…'s questions after the file name, a small dialog: frames per second and the frames to
// export. And the cut of an animation to a range of frames, which the export writes when a range is asked for.
#pragma once

#include <QDialog>
#include <optional>

#include "document.h"
#include "keysketch/io/animation.h"

class QDoubleSpinBox;
class QLabel;
class QSpinBox;

namespace keysketch::app {

struct ExportOptions {
  double fps = 0;                  // 0: the project's
  std::optional<int> first_frame;  // unset: the first posed keyframe's
  std::optional<int> last_frame;   // unset: the last posed keyframe's
};

// The animation from frame `first` to `last` (within its keys' frames, first ≤ last): the in-betweens at the two
// ends become keys there and the keys inside stay, so each frame of the range has the pose the whole animation has
// there. Exact for the rotations (slerp along the same arc), the bone lengths and a linear root path, which is
// what the app exports; a spline root path would get new tangents at the cut.
io::Animation CutAnimation(const io::Animation& animation, int first, int last);

class ExportDialog : public QDialog {
  Q_OBJECT

 public:
  // `first` and `last`: the posed keyframes' first and last frames, the range offered and its default.
  ExportDialog(double fps, int first, int last, QWidget* parent = nullptr);
  ExportOptions options() const;

  // Asks for the document's export; nothing (no question) when no keyframe is posed, nullopt when cancelled.
  static std::optional<ExportOptions> Ask(const Document& document, QWidget* parent);

 private:
  void UpdateSummary();

  QDoubleSpinBox* fps_ = nullptr;
  QSpinBox* first_ = nullptr;
  QSpinBox* last_ = nullptr;
  QLabel* summary_ = nullptr;
};

}  // namespace keysketch::app
