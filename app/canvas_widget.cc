#include "canvas_widget.h"

#include <QDir>
#include <QMouseEvent>
#include <QTabletEvent>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "keysketch/core/limits.h"
#include "keysketch/io/read_file.h"
#include "keysketch/label/labeling.h"

namespace keysketch::app {
namespace {

constexpr double kBasePage = 1000;  // an empty canvas shows a 1000 × 1000 pixel page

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
  update();
  setCursor(tool == Tool::kDraw ? Qt::CrossCursor : tool == Tool::kMove ? Qt::OpenHandCursor : Qt::PointingHandCursor);
  emit toolChanged(tool);
}

void CanvasWidget::SetLightbox(bool on) {
  lightbox_ = on;
  update();
}

void CanvasWidget::SetOnionSkin(const OnionSkin& onion) {
  onion_ = onion;
  onion_.count = std::clamp(onion_.count, 1, 3);
  onion_.opacity = std::clamp(onion_.opacity, 0.0, 1.0);
  update();
}

const io::ProjectKeyframe* CanvasWidget::Current() const {
  const int k = document_->current();
  return k < 0 ? nullptr : &document_->project().keyframes[k];
}

const QImage* CanvasWidget::ImageOf(const io::ProjectKeyframe& keyframe) const {
  if (keyframe.image.empty()) return nullptr;
  const QString path = QDir(document_->BaseDir()).filePath(QString::fromStdString(keyframe.image));
  if (path != image_path_) {
    image_path_ = path;
    // Through the bounded reader: a project naming a pipe or a device as its image must not hang or fill memory.
    // A missing or unreadable image shows as no image; the figure stays.
    Result<std::string> bytes = io::ReadFileBounded(path.toStdString(), kMaxImageFileBytes);
    image_ = bytes ? QImage::fromData(QByteArray::fromStdString(*bytes)) : QImage();
  }
  return image_.isNull() ? nullptr : &image_;
}

QSizeF CanvasWidget::PageSize(const io::ProjectKeyframe& keyframe) const {
  if (keyframe.image_corners.size() == 4) return {keyframe.image_page_size.x(), keyframe.image_page_size.y()};
  return image_.size();
}

QTransform CanvasWidget::PageToWidget() const {
  // The page: the scan under the figure, else a 1000 × 1000 page grown to hold every keyframe's drawing. It does
  // not follow the drawing as it grows, so the view never jumps under the pen.
  QRectF page(0, 0, kBasePage, kBasePage);
  const io::ProjectKeyframe* current = Current();
  if (current && ImageOf(*current)) {
    page = QRectF(QPointF(0, 0), PageSize(*current));
  } else {
    for (const io::ProjectKeyframe& k : document_->project().keyframes) {
      for (const Eigen::Vector2d& p : k.figure.joints_px) page = page.united(QRectF(Q(p), QSizeF(1, 1)));
    }
  }
  const double margin = 12;
  const double s = std::min((width() - 2 * margin) / page.width(), (height() - 2 * margin) / page.height());
  const double dx = (width() - s * page.width()) / 2 - s * page.left();
  const double dy = (height() - s * page.height()) / 2 - s * page.top();
  return QTransform(s, 0, 0, s, dx, dy) * view_;
}

void CanvasWidget::ZoomAbout(const QPointF& widget, double factor) {
  // Between a tenth of the fitted page and 40 times it: far enough to read a sheet's figure, never lost.
  factor = std::clamp(view_.m11() * factor, 0.1, 40.0) / view_.m11();
  fitted_ = false;
  view_ *= QTransform::fromTranslate(-widget.x(), -widget.y()) * QTransform::fromScale(factor, factor) *
           QTransform::fromTranslate(widget.x(), widget.y());
  update();
}

void CanvasWidget::FitFigure() {
  const io::ProjectKeyframe* current = Current();
  if (!current || current->figure.joints_px.size() < 2) return ResetView();
  view_.reset();
  QRectF box;
  for (const Eigen::Vector2d& p : current->figure.joints_px) box = box.united(QRectF(Q(p), QSizeF(1, 1)));
  const QRectF on_widget = PageToWidget().mapRect(box);
  const double margin = 40;
  const double factor = std::min((width() - 2 * margin) / std::max(on_widget.width(), 1.0),
                                 (height() - 2 * margin) / std::max(on_widget.height(), 1.0));
  view_ = QTransform::fromTranslate(-on_widget.center().x(), -on_widget.center().y()) *
          QTransform::fromScale(factor, factor) * QTransform::fromTranslate(width() / 2.0, height() / 2.0);
  fitted_ = view_.m11() <= 40 && view_.m11() >= 0.1;
  if (!fitted_) view_.reset();
  update();
}

void CanvasWidget::ResetView() {
  view_.reset();
  fitted_ = false;
  update();
}

void CanvasWidget::resizeEvent(QResizeEvent*) {
  // A figure fitted before the window took its size (an import on the command line) is fitted to the new size.
  if (fitted_) FitFigure();
}

void CanvasWidget::wheelEvent(QWheelEvent* event) {
  // As in Blender and Krita: the wheel zooms about the pointer, 15% a notch (touchpads send fractions of one).
  const double notches = event->angleDelta().y() / 120.0;
  if (notches != 0) ZoomAbout(event->position(), std::pow(1.15, notches));
  event->accept();
}

QPointF CanvasWidget::ToWidget(const Eigen::Vector2d& page) const { return PageToWidget().map(Q(page)); }

Eigen::Vector2d CanvasWidget::ToPage(const QPointF& widget) const {
  const QPointF p = PageToWidget().inverted().map(widget);
  return {p.x(), p.y()};
}

double CanvasWidget::WidgetToPageScale() const { return 1.0 / PageToWidget().m11(); }

void CanvasWidget::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::MiddleButton) {  // middle drag pans, whatever the tool
    panning_from_ = event->position();
    setCursor(Qt::ClosedHandCursor);
    return;
  }
  if (tablet_down_) return;
  Press(event->position(), event->button(), 0.5);
}
void CanvasWidget::mouseMoveEvent(QMouseEvent* event) {
  if (panning_from_) {
    const QPointF d = event->position() - *panning_from_;
    panning_from_ = event->position();
    view_ *= QTransform::fromTranslate(d.x(), d.y());
    fitted_ = false;
    update();
    return;
  }
  if (tablet_down_) return;
  Move(event->position(), 0.5);
}
void CanvasWidget::mouseReleaseEvent(QMouseEvent* event) {
  if (panning_from_ && event->button() == Qt::MiddleButton) {
    panning_from_.reset();
    setCursor(tool_ == Tool::kDraw   ? Qt::CrossCursor
              : tool_ == Tool::kMove ? Qt::OpenHandCursor
                                     : Qt::PointingHandCursor);
    return;
  }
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
    default: break;
  }
}

void CanvasWidget::Press(const QPointF& at, Qt::MouseButton button, double pressure) {
  const io::ProjectKeyframe* current = Current();
  const Eigen::Vector2d p = ToPage(at);
  if (!current) {
    // An empty project invites drawing: the first stroke starts the first keyframe (Release adds it).
    if (button == Qt::LeftButton && tool_ == Tool::kDraw && document_->project().keyframes.empty()) {
      StartStroke(p, pressure);
    }
    return;
  }
  const double radius = 10 * WidgetToPageScale();
  if (button == Qt::RightButton) {
    CycleLabeling(*current, p, 2 * radius);
  } else if (button != Qt::LeftButton) {
    return;
  } else if (tool_ == Tool::kErase) {
    EraseStroke(*current, p, radius);
  } else if (tool_ == Tool::kMove) {
    GrabJoint(*current, p, radius);
  } else {
    StartStroke(p, pressure);
  }
}

void CanvasWidget::StartStroke(const Eigen::Vector2d& p, double pressure) {
  stroke_ = {p};
  pressure_ = {pressure};
  update();
}

// The next labeling that differs near the joint under the pointer (the paper's right-click).
void CanvasWidget::CycleLabeling(const io::ProjectKeyframe& current, const Eigen::Vector2d& p, double radius) {
  const int joint = NearestJoint(current.figure, p, radius);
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
}

void CanvasWidget::EraseStroke(const io::ProjectKeyframe& current, const Eigen::Vector2d& p, double radius) {
  const int bone = NearestBone(current.figure, p, radius);
  if (bone < 0) return;
  const int stroke = current.bone_strokes[bone];
  const int k = document_->current();
  document_->Edit(tr("Erase stroke"), [&](io::Project& project) {
    if (!DeleteStroke(&project.keyframes[k], stroke)) return false;
    project.keyframes[k].labeling.reset();  // the joints changed: the old labeling means nothing
    return true;
  });
}

// The move tool: a joint under the pointer is picked up to drag; a click on a bone adds a joint there (a limb drawn
// as one line gets its elbow).
void CanvasWidget::GrabJoint(const io::ProjectKeyframe& current, const Eigen::Vector2d& p, double radius) {
  dragged_joint_ = NearestJoint(current.figure, p, 1.5 * radius);
  if (dragged_joint_ < 0) {
    const int bone = NearestBone(current.figure, p, radius);
    if (bone < 0) return;
    const int k = document_->current();
    document_->Edit(tr("Add joint"), [&](io::Project& project) {
      SplitBone(&project.keyframes[k], bone, p);
      project.keyframes[k].labeling.reset();
      return true;
    });
    update();
    return;
  }
  dragged_to_ = p;
  setCursor(Qt::ClosedHandCursor);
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
  if (dragged_joint_ >= 0) {
    DropJoint(ToPage(at));
  } else if (!stroke_.empty()) {
    FinishStroke();
  }
}

// Dropped on another joint, the two are merged (a limb drawn from beside the joint it belongs to); else the joint
// moves there.
void CanvasWidget::DropJoint(const Eigen::Vector2d& to) {
  const int k = document_->current();
  const int joint = dragged_joint_;
  dragged_joint_ = -1;
  setCursor(Qt::OpenHandCursor);
  const Figure& figure = document_->project().keyframes[k].figure;
  const double radius = 10 * WidgetToPageScale();
  int onto = -1;
  for (size_t j = 0; j < figure.joints_px.size(); ++j) {
    const double d = (figure.joints_px[j] - to).norm();
    if (static_cast<int>(j) != joint && d <= radius && (onto < 0 || d < (figure.joints_px[onto] - to).norm())) {
      onto = static_cast<int>(j);
    }
  }
  if (onto >= 0) {
    document_->Edit(tr("Merge joints"), [&](io::Project& project) {
      if (!MergeJoints(&project.keyframes[k], onto, joint)) return false;
      project.keyframes[k].labeling.reset();
      return true;
    });
  } else {
    document_->Edit(tr("Move joint"), [&](io::Project& project) {
      project.keyframes[k].figure.joints_px[joint] = to;
      return true;
    });
  }
  update();
}

void CanvasWidget::FinishStroke() {
  const int k = document_->current();
  std::vector<Eigen::Vector2d> points = std::move(stroke_);
  stroke_.clear();
  pressure_.clear();
  StrokeOptions options;
  const double scale = WidgetToPageScale();  // snap and corner sizes are on screen, whatever the zoom
  options.snap_radius_px *= scale;
  options.corner_tolerance_px *= scale;
  options.min_bone_px *= scale;
  if (k < 0) {  // the first stroke of an empty project: one undo step makes the keyframe and draws it
    if (document_->Edit(tr("Draw stroke"), [&](io::Project& project) {
          if (!project.keyframes.empty()) return false;
          project.keyframes.emplace_back();
          return AddStroke(&project.keyframes[0], points, options) > 0;
        })) {
      document_->SetCurrent(0);
    }
    update();
    return;
  }
  document_->Edit(tr("Draw stroke"), [&](io::Project& project) {
    if (AddStroke(&project.keyframes[k], points, options) == 0) return false;
    project.keyframes[k].labeling.reset();
    return true;
  });
  update();
}

}  // namespace keysketch::app
