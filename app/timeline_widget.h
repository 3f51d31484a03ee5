// The timeline under the canvas, as animators know it from Pencil2D, OpenToonz and Blender: a ruler of frames with
// numbers spaced so they never overlap, a diamond per keyframe (filled when posed, hollow red when not, the
// current one highlighted), the play range (first to last keyframe) lighter than the frames around it, and the
// playhead. A click or drag on the ruler scrubs; dragging a diamond retimes its keyframe between its neighbours,
// one undo step on release.
#pragma once

#include <QString>
#include <QWidget>
#include <vector>

#include "document.h"

class QPainter;

namespace keysketch::app {

class TimelineWidget : public QWidget {
  Q_OBJECT

 public:
  explicit TimelineWidget(Document* document, QWidget* parent = nullptr);

  // The playhead (set by the window; no signal).
  int frame() const { return frame_; }
  void SetFrame(int frame);
  // The play range: the first and last keyframes' frames (0 and 0 without keyframes).
  int first_frame() const;
  int last_frame() const;

  // Where frames and keyframes are drawn, for tests and the mouse.
  double XOf(double frame) const;
  int FrameAt(double x) const;
  QPoint MarkerCentre(int keyframe) const;
  // The ruler's numbers: frames between two of them, and where each is drawn.
  int label_step() const;
  struct Label {
    QRect rect;
    QString text;
  };
  std::vector<Label> Labels() const;

  QSize sizeHint() const override { return {600, 46}; }
  QSize minimumSizeHint() const override { return {120, 46}; }

 signals:
  void frameChosen(int frame);  // a click or drag on the ruler, or a press on a keyframe's diamond

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  bool event(QEvent* event) override;  // tooltips

 private:
  void UpdateView();                      // the frames shown, from the keyframes (kept still while a diamond moves)
  int MarkerAt(const QPointF& at) const;  // the keyframe whose diamond is under `at`, or -1
  int MarkerFrame(int keyframe) const;    // its frame, or where it is being dragged to
  QRect PlayheadBox() const;
  // paintEvent's layers, back to front.
  void PaintRuler(QPainter* painter) const;
  void PaintMarker(QPainter* painter, int keyframe) const;
  void PaintPlayhead(QPainter* painter) const;

  Document* document_;
  int frame_ = 0;
  double view_first_ = 0, view_last_ = 24;  // the frames at the left and right ends
  bool scrubbing_ = false;
  int dragged_ = -1;    // the keyframe whose diamond is being dragged
  int drag_frame_ = 0;  // where it would go
};

}  // namespace keysketch::app
