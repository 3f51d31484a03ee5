#include "canvas_widget.h"

#include <QDir>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QTabletEvent>
#include <algorithm>

#include "keysketch/label/labeling.h"

namespace keysketch::app {
namespace {

constexpr double kBasePage = 1000;  // an empty canvas shows a 1000 × 1000 pixel page

QPointF Q(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

}  // namespace

CanvasWidget::CanvasWidget(Document* document, QWidget* parent) : QWidget(parent), document_(document) {
  setMouseTracking(false);
  setAttribute(Qt::WA_TabletTracking, false);
  setMinimumSize(320, 320);
  setCursor(Qt::CrossCursor);
  connect(document_, &Document::changed, this, qOverload<>(&QWidget::update));
  connect(document_, &Document::currentChanged, this, [this] {
    stroke_.clear();
    dragged_joint_ = -1;
    update();
  });
}

void CanvasWidget::SetTool(Tool tool) {
  if (tool == tool_) return;
  tool_ = tool;
  setCursor(tool == Tool::kDraw ? Qt::CrossCursor : tool == Tool::kMove ? Qt::OpenHandCursor : Qt::PointingHandCursor);
  emit toolChanged(tool);
}

void CanvasWidget::SetLightbox(bool on) {
  lightbox_ = on;
  update();
}

const io::ProjectKeyframe* CanvasWidget::Current() const {
  const int k = document_->current();
  return k < 0 ? nullptr : &document_->project().keyframes[k];
}

const QImage* CanvasWidget::ImageOf(const io::ProjectKeyframe& keyframe) {
  if (keyframe.image.empty()) return nullptr;
  const QString path = QDir(document_->BaseDir()).filePath(QString::fromStdString(keyframe.image));
  if (path != image_path_) {
    image_path_ = path;
    image_ = QImage(path);  // a missing or unreadable image shows as no image; the figure stays
  }
  return image_.isNull() ? nullptr : &image_;
}

void CanvasWidget::UpdateTransform() {
  // The page: the scan under the figure, else the drawings of every keyframe with room around them (so that the
  // view does not jump between keyframes), else an empty 1000 × 1000 page.
  QRectF page;
  const io::ProjectKeyframe* current = Current();
  if (current && ImageOf(*current)) {
    page = QRectF(0, 0, image_.width(), image_.height());
  } else {
    for (const io::ProjectKeyframe& k : document_->project().keyframes) {
      for (const Eigen::Vector2d& p : k.figure.joints_px) page = page.united(QRectF(Q(p), QSizeF(1, 1)));
    }
    if (page.isEmpty()) {
      page = QRectF(0, 0, kBasePage, kBasePage);
    } else {
      const double side = std::max({page.width(), page.height(), 0.4 * kBasePage}) * 1.3;
      page = QRectF(page.center() - QPointF(side / 2, side / 2), QSizeF(side, side));
    }
  }
  const double margin = 12;
  const double s = std::min((width() - 2 * margin) / page.width(), (height() - 2 * margin) / page.height());
  const double dx = (width() - s * page.width()) / 2 - s * page.left();
  const double dy = (height() - s * page.height()) / 2 - s * page.top();
  page_to_widget_ = QTransform(s, 0, 0, s, dx, dy);
}

QPointF CanvasWidget::ToWidget(const Eigen::Vector2d& page) const { return page_to_widget_.map(Q(page)); }

Eigen::Vector2d CanvasWidget::ToPage(const QPointF& widget) const {
  const QPointF p = page_to_widget_.inverted().map(widget);
  return {p.x(), p.y()};
}

double CanvasWidget::WidgetToPageScale() const { return 1.0 / page_to_widget_.m11(); }

void CanvasWidget::paintEvent(QPaintEvent*) {
  UpdateTransform();
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.fillRect(rect(), QColor(0xe8, 0xe6, 0xe1));
  const io::ProjectKeyframe* current = Current();
  painter.save();
  painter.setTransform(page_to_widget_);
  const QImage* image = current ? ImageOf(*current) : nullptr;
  if (image) {
    painter.drawImage(QPointF(0, 0), *image);
    painter.fillRect(QRectF(0, 0, image->width(), image->height()), QColor(255, 255, 255, 110));  // fade the scan
  } else {
    const QRectF page = page_to_widget_.inverted().mapRect(QRectF(rect()).adjusted(12, 12, -12, -12));
    painter.fillRect(page, Qt::white);
  }
  painter.restore();
  if (!current) {
    painter.setPen(QColor(90, 90, 90));
    painter.drawText(rect(), Qt::AlignCenter, tr("No keyframe yet.\nKeyframe › New keyframe (Ctrl+K), then draw."));
    return;
  }
  const double unit = 1.0;  // widget pixels
  auto draw_figure = [&](const io::ProjectKeyframe& k, QColor bone, QColor joint, double width, int moved, Eigen::Vector2d to) {
    auto at = [&](int j) { return ToWidget(j == moved ? to : k.figure.joints_px[j]); };
    painter.setPen(QPen(bone, width, Qt::SolidLine, Qt::RoundCap));
    for (auto [a, b] : k.figure.bones) painter.drawLine(at(a), at(b));
    painter.setPen(Qt::NoPen);
    painter.setBrush(joint);
    for (size_t j = 0; j < k.figure.joints_px.size(); ++j) painter.drawEllipse(at(static_cast<int>(j)), width * 1.6, width * 1.6);
  };
  // The lightbox: the keyframe before, faintly.
  const int index = document_->current();
  if (lightbox_ && index > 0) {
    draw_figure(document_->project().keyframes[index - 1], QColor(120, 160, 230, 90), QColor(120, 160, 230, 90), 3 * unit,
                -1, {});
  }
  draw_figure(*current, QColor(30, 30, 30), QColor(200, 60, 40), 3.5 * unit, dragged_joint_, dragged_to_);
  // Labels, when the figure is labeled.
  const KeyframeResult& result = document_->evaluation().keyframes[index];
  if (result.posed && dragged_joint_ < 0) {
    QFont font = painter.font();
    font.setPointSizeF(8.5);
    painter.setFont(font);
    painter.setPen(QColor(20, 70, 160));
    const Labeling& labeling = result.labeling();
    for (size_t j = 0; j < current->figure.joints_px.size(); ++j) {
      painter.drawText(ToWidget(current->figure.joints_px[j]) + QPointF(7, -6),
                       QString::fromStdString(document_->skeleton().joint_names[labeling[j]]));
    }
  }
  // The stroke being drawn, its width following the pen's pressure.
  if (stroke_.size() > 1) {
    for (size_t i = 1; i < stroke_.size(); ++i) {
      painter.setPen(QPen(QColor(30, 30, 30), 1.5 + 3 * pressure_[i], Qt::SolidLine, Qt::RoundCap));
      painter.drawLine(ToWidget(stroke_[i - 1]), ToWidget(stroke_[i]));
    }
  }
  // What keeps this keyframe from a pose.
  if (!result.posed && !result.problem.empty()) {
    painter.setPen(QColor(150, 40, 30));
    painter.drawText(rect().adjusted(16, 0, -16, -16), Qt::AlignBottom | Qt::AlignLeft | Qt::TextWordWrap,
                     QString::fromStdString(result.problem));
  }
}

void CanvasWidget::mousePressEvent(QMouseEvent* event) {
  if (tablet_down_) return;
  Press(event->position(), event->button(), 0.5);
}
void CanvasWidget::mouseMoveEvent(QMouseEvent* event) {
  if (tablet_down_) return;
  Move(event->position(), 0.5);
}
void CanvasWidget::mouseReleaseEvent(QMouseEvent* event) {
  if (tablet_down_) return;
  Release(event->position());
}

void CanvasWidget::tabletEvent(QTabletEvent* event) {
  // The pen's own events, with pressure; Qt then skips the synthesized mouse events because we accept these.
  event->accept();
  switch (event->type()) {
    case QEvent::TabletPress:
      tablet_down_ = true;
      Press(event->position(), event->button(), event->pressure());
      break;
    case QEvent::TabletMove:
      if (tablet_down_) Move(event->position(), event->pressure());
      break;
    case QEvent::TabletRelease:
      if (tablet_down_) Release(event->position());
      tablet_down_ = false;
      break;
    default:
      break;
  }
}

void CanvasWidget::Press(const QPointF& at, Qt::MouseButton button, double pressure) {
  UpdateTransform();
  const io::ProjectKeyframe* current = Current();
  if (!current) return;
  const Eigen::Vector2d p = ToPage(at);
  const double radius = 10 * WidgetToPageScale();
  if (button == Qt::RightButton) {
    // Cycle the labeling near the joint under the pointer.
    const int joint = NearestJoint(current->figure, p, 2 * radius);
    const KeyframeResult& result = document_->evaluation().keyframes[document_->current()];
    if (joint < 0 || !result.posed) return;
    const int next = NextLabelingNear(result.keyframe.labelings, result.keyframe.labeling, joint);
    if (next == result.keyframe.labeling) return;
    const Labeling labeling = result.keyframe.labelings[next];
    const int k = document_->current();
    document_->Edit(tr("Change labeling"), [&](io::Project& project) {
      project.keyframes[k].labeling = labeling;
      return true;
    });
    return;
  }
  if (button != Qt::LeftButton) return;
  if (tool_ == Tool::kErase) {
    const int bone = NearestBone(current->figure, p, radius);
    if (bone < 0) return;
    const int stroke = current->bone_strokes[bone];
    const int k = document_->current();
    document_->Edit(tr("Erase stroke"), [&](io::Project& project) {
      if (!DeleteStroke(&project.keyframes[k], stroke)) return false;
      project.keyframes[k].labeling.reset();  // the joints changed: the old labeling means nothing
      return true;
    });
    return;
  }
  if (tool_ == Tool::kMove) {
    dragged_joint_ = NearestJoint(current->figure, p, 1.5 * radius);
    dragged_to_ = p;
    if (dragged_joint_ >= 0) setCursor(Qt::ClosedHandCursor);
    update();
    return;
  }
  stroke_ = {p};
  pressure_ = {pressure};
  update();
}

void CanvasWidget::Move(const QPointF& at, double pressure) {
  const Eigen::Vector2d p = ToPage(at);
  if (dragged_joint_ >= 0) {
    dragged_to_ = p;
    update();
    return;
  }
  if (stroke_.empty()) return;
  stroke_.push_back(p);
  pressure_.push_back(pressure);
  update();
}

void CanvasWidget::Release(const QPointF& at) {
  const int k = document_->current();
  if (dragged_joint_ >= 0) {
    const int joint = dragged_joint_;
    const Eigen::Vector2d to = ToPage(at);
    dragged_joint_ = -1;
    setCursor(Qt::OpenHandCursor);
    document_->Edit(tr("Move joint"), [&](io::Project& project) {
      Figure& figure = project.keyframes[k].figure;
      for (size_t j = 0; j < figure.joints_px.size(); ++j) {
        if (static_cast<int>(j) != joint && (figure.joints_px[j] - to).norm() < 1) return false;  // onto another
      }
      figure.joints_px[joint] = to;
      return true;
    });
    update();
    return;
  }
  if (stroke_.empty() || k < 0) return;
  std::vector<Eigen::Vector2d> points = std::move(stroke_);
  stroke_.clear();
  pressure_.clear();
  StrokeOptions options;
  const double scale = WidgetToPageScale();  // snap and corner sizes are on screen, whatever the zoom
  options.snap_radius_px *= scale;
  options.corner_tolerance_px *= scale;
  options.min_bone_px *= scale;
  document_->Edit(tr("Draw stroke"), [&](io::Project& project) {
    if (AddStroke(&project.keyframes[k], points, options) == 0) return false;
    project.keyframes[k].labeling.reset();
    return true;
  });
  update();
}

}  // namespace keysketch::app
