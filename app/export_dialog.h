// File › Export animation…'s questions after the file name, a small dialog: frames per second and the frames to
// export.
#pragma once

#include <QDialog>
#include <optional>

#include "document.h"
#include "keysketch/animate/animation.h"

class QDoubleSpinBox;
class QLabel;
class QSpinBox;

namespace keysketch::app {

struct ExportOptions {
  double fps = 0;                  // 0: the project's
  std::optional<int> first_frame;  // unset: the first posed keyframe's
  std::optional<int> last_frame;   // unset: the last posed keyframe's
};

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
