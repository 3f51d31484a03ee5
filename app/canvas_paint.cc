// The canvas's painting (canvas_widget.h): the page or scan under the drawing, the onion skin, the figure, its
// labels placed apart, and the stroke being drawn.
#include <QFontMetrics>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

#include "canvas_widget.h"
#include "keysketch/label/labeling.h"

namespace keysketch::app {
namespace {

// Where each joint's label goes: beside its joint, on the first of eight sides where it covers no label placed
// before it and no joint; where all eight are taken, the same eight sides a line farther out, and so on, so that
// joints drawn close (a stick figure's shoulders at its neck) get labels apart. Past the rings, where it covers
// least.
std::vector<QRectF> PlaceLabels(const std::vector<QPointF>& joints, const QStringList& names,
                                const QFontMetrics& metrics) {
  std::vector<QRectF> placed;
  const double dot = 6;
  auto cover = [&](const QRectF& r) {
    double area = 0;
    for (const QRectF& other : placed) {
      const QRectF both = r.intersected(other);
      area += both.width() * both.height();
    }
    for (const QPointF& j : joints) {
      const QRectF both = r.intersected(QRectF(j - QPointF(dot, dot), QSizeF(2 * dot, 2 * dot)));
      area += both.width() * both.height();
    }
    return area;
  };
  for (size_t i = 0; i < joints.size(); ++i) {
    const QSizeF size(metrics.horizontalAdvance(names[i]) + 2, metrics.height());
    const QPointF& j = joints[i];
    const double w = size.width(), h = size.height();
    QRectF best;
    double least = -1;
    for (int ring = 0; ring < 6 && least != 0; ++ring) {
      const double gap = 7 + ring * h;
      // Right-up first (where labels always went), then round the joint.
      const QPointF corners[] = {{j.x() + gap, j.y() - gap - h},     {j.x() + gap, j.y() + gap},
                                 {j.x() - gap - w, j.y() - gap - h}, {j.x() - gap - w, j.y() + gap},
                                 {j.x() + gap, j.y() - h / 2},       {j.x() - gap - w, j.y() - h / 2},
                                 {j.x() - w / 2, j.y() - gap - h},   {j.x() - w / 2, j.y() + gap}};
      for (const QPointF& corner : corners) {
        const QRectF r(corner, size);
        const double c = cover(r);
        if (least < 0 || c < least) best = r, least = c;
        if (c == 0) break;
      }
    }
    placed.push_back(best);
  }
  return placed;
}

}  // namespace

void CanvasWidget::paintEvent(QPaintEvent*) {
  // Computed once a paint: PageToWidget reads every keyframe's joints when there is no scan.
  const QTransform page_to_widget = PageToWidget();
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.fillRect(rect(), QColor(0xe8, 0xe6, 0xe1));
  label_boxes_.clear();
  const io::ProjectKeyframe* current = Current();
  PaintPage(painter, page_to_widget, current);
  if (!current) {
    PaintStroke(painter, page_to_widget);
    painter.setPen(QColor(90, 90, 90));
    painter.drawText(rect(), Qt::AlignCenter,
                     tr("Draw here to start the first keyframe.\nStrokes snap at their ends; corners become joints."));
    return;
  }
  // The onion skin: the farthest keyframes first, so the nearest lie on top; each step away fainter.
  const int index = document_->current();
  const std::vector<io::ProjectKeyframe>& keyframes = document_->project().keyframes;
  if (lightbox_) {
    for (int away = onion_.count; away >= 1; --away) {
      const int alpha = static_cast<int>(std::lround(255 * onion_.opacity * (onion_.count + 1 - away) / onion_.count));
      const QColor before(60, 110, 230, alpha), after(40, 170, 70, alpha);
      if (onion_.previous && index - away >= 0) {
        PaintFigure(painter, page_to_widget, keyframes[index - away], before, before, 3, -1, {});
      }
      if (onion_.next && index + away < static_cast<int>(keyframes.size())) {
        PaintFigure(painter, page_to_widget, keyframes[index + away], after, after, 3, -1, {});
      }
    }
  }
  PaintFigure(painter, page_to_widget, *current, QColor(30, 30, 30), QColor(200, 60, 40), 3.5, dragged_joint_,
              dragged_to_);
  const KeyframeResult& result = document_->evaluation().keyframes[index];
  if (result.posed && dragged_joint_ < 0) PaintLabels(painter, page_to_widget, *current, result.labeling());
  PaintStroke(painter, page_to_widget);
  // What the tool does, in a corner.
  painter.setPen(QColor(110, 110, 110));
  const QString hint = tool_ == Tool::kDraw ? tr("Draw: drag a stroke per bone or limb; corners become joints")
                       : tool_ == Tool::kMove
                           ? tr("Move: drag a joint (onto another to merge them); click a bone to add a joint")
                           : tr("Erase: click a stroke");
  painter.drawText(rect().adjusted(16, 14, -16, 0), Qt::AlignTop | Qt::AlignLeft,
                   hint + tr("  ·  right-click a joint: next labeling"));
  if (!result.posed && !result.problem.empty()) PaintDifferences(painter, page_to_widget, *current, result);
}

void CanvasWidget::PaintPage(QPainter& painter, const QTransform& page_to_widget,
                             const io::ProjectKeyframe* current) const {
  painter.save();
  painter.setTransform(page_to_widget);
  const QImage* image = current ? ImageOf(*current) : nullptr;
  if (image) {
    const QSizeF size = PageSize(*current);
    QTransform flatten;  // a photo taken at an angle: its page flattened, as the figure was read from it
    if (current->image_corners.size() == 4) {
      QPolygonF photo, flat;
      for (const Eigen::Vector2d& c : current->image_corners) photo << Q(c);
      flat << QPointF(0, 0) << QPointF(size.width(), 0) << QPointF(size.width(), size.height())
           << QPointF(0, size.height());
      if (!QTransform::quadToQuad(photo, flat, flatten)) flatten.reset();
    }
    painter.setRenderHint(QPainter::SmoothPixmapTransform);
    painter.setClipRect(QRectF(QPointF(0, 0), size));
    painter.setTransform(flatten * page_to_widget);
    painter.drawImage(QPointF(0, 0), *image);
    painter.setTransform(page_to_widget);
    painter.fillRect(QRectF(QPointF(0, 0), size), QColor(255, 255, 255, 110));  // fade the scan
  } else {
    const QRectF page = page_to_widget.inverted().mapRect(QRectF(rect()).adjusted(12, 12, -12, -12));
    painter.fillRect(page, Qt::white);
  }
  painter.restore();
}

void CanvasWidget::PaintStroke(QPainter& painter, const QTransform& page_to_widget) const {
  // The stroke being drawn, its width following the pen's pressure.
  for (size_t i = 1; i < stroke_.size(); ++i) {
    painter.setPen(QPen(QColor(30, 30, 30), 1.5 + 3 * pressure_[i], Qt::SolidLine, Qt::RoundCap));
    painter.drawLine(page_to_widget.map(Q(stroke_[i - 1])), page_to_widget.map(Q(stroke_[i])));
  }
}

void CanvasWidget::PaintFigure(QPainter& painter, const QTransform& page_to_widget, const io::ProjectKeyframe& k,
                               QColor bone, QColor joint, double width, int moved, Eigen::Vector2d to) const {
  auto at = [&](int j) { return page_to_widget.map(Q(j == moved ? to : k.figure.joints_px[j])); };
  painter.setPen(QPen(bone, width, Qt::SolidLine, Qt::RoundCap));
  for (auto [a, b] : k.figure.bones) painter.drawLine(at(a), at(b));
  painter.setPen(Qt::NoPen);
  painter.setBrush(joint);
  for (size_t j = 0; j < k.figure.joints_px.size(); ++j) {
    painter.drawEllipse(at(static_cast<int>(j)), width * 1.6, width * 1.6);
  }
}

void CanvasWidget::PaintLabels(QPainter& painter, const QTransform& page_to_widget, const io::ProjectKeyframe& k,
                               const Labeling& labeling) {
  QFont font = painter.font();
  font.setPointSizeF(8.5);
  painter.setFont(font);
  const QColor blue(20, 70, 160);
  std::vector<QPointF> at;
  QStringList names;
  for (size_t j = 0; j < k.figure.joints_px.size(); ++j) {
    at.push_back(page_to_widget.map(Q(k.figure.joints_px[j])));
    names << QString::fromStdString(document_->skeleton().joint_names[labeling[j]]);
  }
  label_boxes_ = PlaceLabels(at, names, painter.fontMetrics());
  for (size_t j = 0; j < label_boxes_.size(); ++j) {
    const QRectF& box = label_boxes_[j];
    // A label pushed out past its neighbours' keeps a thin line to its joint.
    const QPointF nearest(std::clamp(at[j].x(), box.left(), box.right()),
                          std::clamp(at[j].y(), box.top(), box.bottom()));
    if (QLineF(at[j], nearest).length() > 12 + box.height() / 2) {
      painter.setPen(QPen(QColor(blue.red(), blue.green(), blue.blue(), 110), 1));
      painter.drawLine(at[j], nearest);
    }
    painter.setPen(blue);
    painter.drawText(box, Qt::AlignCenter, names[j]);
  }
}

void CanvasWidget::PaintDifferences(QPainter& painter, const QTransform& page_to_widget, const io::ProjectKeyframe& k,
                                    const KeyframeResult& result) const {
  // What keeps this keyframe from a pose: each place where the drawing and the template differ is marked and
  // numbered on the figure, and said in words beneath.
  const auto to_widget = [&](int joint) { return page_to_widget.map(Q(k.figure.joints_px[joint])); };
  const int joints = static_cast<int>(k.figure.joints_px.size()), bones = static_cast<int>(k.figure.bones.size());
  QStringList lines;
  const QColor mark(230, 120, 20);
  for (size_t i = 0; i < result.differences.size(); ++i) {
    const FigureDifference& d = result.differences[i];
    painter.setPen(QPen(QColor(230, 120, 20, 140), 10, Qt::SolidLine, Qt::RoundCap));
    for (int b : d.bones) {
      if (b >= 0 && b < bones)
        painter.drawLine(to_widget(k.figure.bones[b].first), to_widget(k.figure.bones[b].second));
    }
    painter.setPen(QPen(mark, 2.5));
    painter.setBrush(Qt::NoBrush);
    QPointF badge;
    for (int j : d.joints) {
      if (j < 0 || j >= joints) continue;
      const QPointF at = to_widget(j);
      painter.drawEllipse(at, 10, 10);
      if (badge.isNull() || at.y() < badge.y()) badge = at;
    }
    const QString number = QString::number(i + 1);
    if (!badge.isNull()) {
      const QRectF circle(badge + QPointF(-26, -26), QSizeF(18, 18));
      painter.setPen(Qt::NoPen);
      painter.setBrush(mark);
      painter.drawEllipse(circle);
      painter.setPen(Qt::white);
      painter.drawText(circle, Qt::AlignCenter, number);
    }
    lines << (result.differences.size() > 1 ? number + ". " : QString()) + QString::fromStdString(d.message);
  }
  if (lines.isEmpty()) lines << QString::fromStdString(result.problem);
  painter.setPen(QColor(150, 40, 30));
  painter.drawText(rect().adjusted(16, 0, -16, -16), Qt::AlignBottom | Qt::AlignLeft | Qt::TextWordWrap,
                   lines.join('\n'));
}

}  // namespace keysketch::app
