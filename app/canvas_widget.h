// The drawing canvas: the current keyframe's stick figure drawn with strokes (mouse or tablet pen), its joints
// moved, its strokes erased, its labels shown; the previous keyframe faintly beneath (the lightbox) and a scanned
// page under its figure. A right-click near a joint cycles the labeling there.
#pragma once

#include <QColor>
#include <QImage>
#include <QPointF>
#include <QTransform>
#include <QWidget>
#include <optional>
#include <vector>

#include "document.h"
#include "figure_editing.h"

class QPainter;

namespace keysketch::app {

// A page point as a Qt point, for the canvas's view, input and painting.
inline QPointF Q(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

class CanvasWidget : public QWidget {
  Q_OBJECT

 public:
  enum class Tool { kDraw, kMove, kErase };

  explicit CanvasWidget(Document* document, QWidget* parent = nullptr);

  Tool tool() const { return tool_; }
  void SetTool(Tool tool);
  // The onion skin (lightbox): keyframes before the current one in blue and after it in green, beneath it and
  // fainter with distance, as Pencil2D draws them. lightbox() turns it all on or off (O).
  struct OnionSkin {
    bool previous = true;
    bool next = false;
    int count = 1;         // keyframes on each side, 1–3
    double opacity = 0.5;  // of the nearest; the further ones fade towards nothing
    bool operator==(const OnionSkin&) const = default;
  };
  bool lightbox() const { return lightbox_; }
  void SetLightbox(bool on);
  const OnionSkin& onion_skin() const { return onion_; }
  void SetOnionSkin(const OnionSkin& onion);
  // Widget position ↔ figure pixels.
  QPointF ToWidget(const Eigen::Vector2d& page) const;
  Eigen::Vector2d ToPage(const QPointF& widget) const;

  // Zoom by `factor` about a widget point (the wheel does this about the pointer), fit the current figure to the
  // view (F; it stays fitted as the window resizes, until the user zooms or pans), or show the whole page again
  // (Home).
  void ZoomAbout(const QPointF& widget, double factor);
  void FitFigure();
  void ResetView();
  double zoom() const { return view_.m11(); }
  // Where the last paint put the joints' labels (widget pixels, one per drawn joint; empty when unlabeled).
  const std::vector<QRectF>& label_boxes() const { return label_boxes_; }

  QSize sizeHint() const override { return {640, 640}; }

 signals:
  void toolChanged(Tool tool);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void tabletEvent(QTabletEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  // The paint's parts, in the order they are drawn; `page_to_widget` is PageToWidget() for the paint.
  void PaintPage(QPainter& painter, const QTransform& page_to_widget, const io::ProjectKeyframe* current) const;
  void PaintFigure(QPainter& painter, const QTransform& page_to_widget, const io::ProjectKeyframe& k, QColor bone,
                   QColor joint, double width, int moved, Eigen::Vector2d to) const;
  void PaintLabels(QPainter& painter, const QTransform& page_to_widget, const io::ProjectKeyframe& k,
                   const Labeling& labeling);  // sets label_boxes_
  void PaintStroke(QPainter& painter, const QTransform& page_to_widget) const;
  void PaintDifferences(QPainter& painter, const QTransform& page_to_widget, const io::ProjectKeyframe& k,
                        const KeyframeResult& result) const;
  void Press(const QPointF& at, Qt::MouseButton button, double pressure);
  void Move(const QPointF& at, double pressure);
  void Release(const QPointF& at);
  // The steps of a press and a release, by tool.
  void StartStroke(const Eigen::Vector2d& p, double pressure);
  void CycleLabeling(const io::ProjectKeyframe& current, const Eigen::Vector2d& p, double radius);
  void EraseStroke(const io::ProjectKeyframe& current, const Eigen::Vector2d& p, double radius);
  void GrabJoint(const io::ProjectKeyframe& current, const Eigen::Vector2d& p, double radius);
  void DropJoint(const Eigen::Vector2d& to);
  void FinishStroke();
  QTransform PageToWidget() const;  // from the current keyframes and widget size, never stale
  const io::ProjectKeyframe* Current() const;
  double WidgetToPageScale() const;
  const QImage* ImageOf(const io::ProjectKeyframe& keyframe) const;
  QSizeF PageSize(const io::ProjectKeyframe& keyframe) const;  // the flattened page, or the image (ImageOf first)

  Document* document_;
  Tool tool_ = Tool::kDraw;
  bool lightbox_ = true;
  OnionSkin onion_;
  // The stroke being drawn (page pixels) and the pen pressure along it.
  std::vector<Eigen::Vector2d> stroke_;
  std::vector<double> pressure_;
  // A joint being dragged: its index and where it is now (committed on release).
  int dragged_joint_ = -1;
  Eigen::Vector2d dragged_to_ = Eigen::Vector2d::Zero();
  bool tablet_down_ = false;
  // The user's zoom and pan, applied after fitting the page to the widget; and a middle-button pan under way.
  QTransform view_;
  bool fitted_ = false;
  std::vector<QRectF> label_boxes_;  // view_ fits the figure (FitFigure), so a resize fits it again
  std::optional<QPointF> panning_from_;
  mutable QString image_path_;  // the cached image's path
  mutable QImage image_;
};

}  // namespace keysketch::app
