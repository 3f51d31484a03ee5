#include "timeline_widget.h"

#include <QHelpEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QToolTip>
#include <algorithm>
#include <cmath>

#include "keysketch/core/limits.h"

namespace keysketch::app {
namespace {

constexpr double kMargin = 10;    // room at either end for a whole diamond
constexpr int kRulerHeight = 22;  // numbers and ticks; the keyframes' row is below
constexpr double kDiamond = 6;    // half the diamond's height
constexpr double kPick = 8;       // how near a press must be to a diamond to take it

QFont RulerFont(QFont font) {
  font.setPointSizeF(8);
  return font;
}

QPainterPath Diamond(QPointF c, double r) {
  QPainterPath path;
  path.moveTo(c.x(), c.y() - r);
  path.lineTo(c.x() + r, c.y());
  path.lineTo(c.x(), c.y() + r);
  path.lineTo(c.x() - r, c.y());
  path.closeSubpath();
  return path;
}

}  // namespace

TimelineWidget::TimelineWidget(Document* document, QWidget* parent) : QWidget(parent), document_(document) {
  setMouseTracking(true);       // the cursor says where a diamond can be dragged
  setFocusPolicy(Qt::NoFocus);  // , . and the other keys stay the window's shortcuts
  setMinimumHeight(sizeHint().height());
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  connect(document_, &Document::changed, this, [this] {
    // A drag whose keyframe went away under it (an undo by key while dragging) is dropped.
    if (dragged_ >= static_cast<int>(document_->project().keyframes.size())) dragged_ = -1;
    UpdateView();
    update();
  });
  connect(document_, &Document::currentChanged, this, qOverload<>(&QWidget::update));
  UpdateView();
}

void TimelineWidget::SetFrame(int frame) {
  if (frame == frame_) return;
  frame_ = frame;
  update();
}

int TimelineWidget::first_frame() const {
  const io::Project& p = document_->project();
  return p.keyframes.empty() ? 0 : p.keyframes.front().frame;
}

int TimelineWidget::last_frame() const {
  const io::Project& p = document_->project();
  return p.keyframes.empty() ? 0 : p.keyframes.back().frame;
}

void TimelineWidget::UpdateView() {
  if (dragged_ >= 0) return;  // the ruler stays still under a diamond being dragged
  const double first = first_frame(), last = last_frame();
  // Some frames either side of the keys, so the first and last keys can be dragged outwards.
  const double pad = std::max(3.0, 0.06 * (last - first));
  view_first_ = std::max(0.0, first - pad);
  view_last_ = std::max(last + pad, view_first_ + 12);
}

double TimelineWidget::XOf(double frame) const {
  const double per_frame = (width() - 2 * kMargin) / (view_last_ - view_first_);
  return kMargin + (frame - view_first_) * per_frame;
}

int TimelineWidget::FrameAt(double x) const {
  const double per_frame = (width() - 2 * kMargin) / (view_last_ - view_first_);
  const double f = std::round(view_first_ + (x - kMargin) / per_frame);
  return static_cast<int>(std::clamp(f, std::ceil(view_first_), std::floor(view_last_)));
}

int TimelineWidget::MarkerFrame(int keyframe) const {
  return keyframe == dragged_ ? drag_frame_ : document_->project().keyframes[keyframe].frame;
}

QPoint TimelineWidget::MarkerCentre(int keyframe) const {
  return QPointF(XOf(MarkerFrame(keyframe)), (kRulerHeight + height()) / 2.0).toPoint();
}

int TimelineWidget::MarkerAt(const QPointF& at) const {
  if (at.y() < kRulerHeight - 2) return -1;  // on the ruler: scrubbing
  int best = -1;
  double nearest = kPick;
  const int n = static_cast<int>(document_->project().keyframes.size());
  for (int k = 0; k < n; ++k) {
    const double d = std::abs(XOf(MarkerFrame(k)) - at.x());
    if (d > kPick) continue;
    if (k == document_->current()) return k;  // drawn on top, so taken first
    if (d <= nearest) nearest = d, best = k;
  }
  return best;
}

int TimelineWidget::label_step() const {
  const QFontMetrics metrics(RulerFont(font()));
  // Room for the widest number and a gap on each side; steps of 1, 2, 5 × 10ⁿ as rulers have.
  const double room = metrics.horizontalAdvance(QString::number(static_cast<int>(view_last_))) + 12;
  const double per_frame = (width() - 2 * kMargin) / (view_last_ - view_first_);
  for (int step = 1;; step *= 10) {
    for (int m : {1, 2, 5}) {
      if (step * m * per_frame >= room || step * m >= kMaxAnimationFrames) return step * m;
    }
  }
}

QRect TimelineWidget::PlayheadBox() const {
  const QFontMetrics metrics(RulerFont(font()));
  const int w = metrics.horizontalAdvance(QString::number(frame_)) + 8, h = metrics.height() + 2;
  const int left = std::clamp(static_cast<int>(std::lround(XOf(frame_) - w / 2.0)), 0, std::max(0, width() - w));
  return {left, 0, w, h};
}

std::vector<TimelineWidget::Label> TimelineWidget::Labels() const {
  const QFontMetrics metrics(RulerFont(font()));
  const int step = label_step();
  const QRect playhead = PlayheadBox().adjusted(-3, 0, 3, 0);
  std::vector<Label> labels;
  for (long f = static_cast<long>(std::ceil(view_first_ / step)) * step; f <= view_last_; f += step) {
    const QString text = QString::number(f);
    const int w = metrics.horizontalAdvance(text) + 2;
    const QRect r(static_cast<int>(std::lround(XOf(f) - w / 2.0)), 1, w, metrics.height());
    // Whole numbers only, and none under the playhead's own.
    if (r.left() < 0 || r.right() >= width() || r.intersects(playhead)) continue;
    labels.push_back({r, text});
  }
  return labels;
}

// The play range lighter than the frames outside it, as Blender shows them; the ticks and frame numbers.
void TimelineWidget::PaintRuler(QPainter* painter) const {
  const io::Project& p = document_->project();
  painter->fillRect(rect(), QColor(0xc9, 0xc7, 0xc2));
  if (!p.keyframes.empty()) {
    const double a = XOf(first_frame()), b = XOf(last_frame());
    painter->fillRect(QRectF(a, 0, std::max(b - a, 1.0), height()), QColor(0xf4, 0xf3, 0xf0));
  }
  painter->setPen(QColor(0xa0, 0x9e, 0x98));
  painter->drawLine(QPointF(0, kRulerHeight - 0.5), QPointF(width(), kRulerHeight - 0.5));
  // Ticks: a long one at every number, short ones between where there is room for them.
  const int step = label_step();
  const double per_frame = (width() - 2 * kMargin) / (view_last_ - view_first_);
  int minor = step;
  for (int m : {1, 2, 5, 10}) {
    if (step % m == 0 && m * per_frame >= 5) {
      minor = m;
      break;
    }
  }
  painter->setPen(QColor(0x80, 0x7e, 0x78));
  const int label_bottom = QFontMetrics(painter->font()).height() + 1;
  for (long f = static_cast<long>(std::ceil(view_first_ / minor)) * minor; f <= view_last_; f += minor) {
    const double x = std::round(XOf(f)) + 0.5;
    painter->drawLine(QPointF(x, f % step == 0 ? label_bottom : kRulerHeight - 5), QPointF(x, kRulerHeight - 1));
  }
  painter->setPen(QColor(0x30, 0x30, 0x30));
  for (const Label& label : Labels()) painter->drawText(label.rect, Qt::AlignCenter, label.text);
}

// A keyframe's diamond: filled when posed, hollow and red when not; the current one larger, over a highlight.
void TimelineWidget::PaintMarker(QPainter* painter, int k) const {
  const ShotResult& e = document_->evaluation();
  const int current = document_->current();
  const QPointF c = MarkerCentre(k);
  const bool posed = k < static_cast<int>(e.keyframes.size()) && e.keyframes[k].posed;
  if (k == current) {
    painter->setPen(Qt::NoPen);
    painter->setBrush(QColor(240, 150, 30, 90));
    const QRectF under(c.x() - kDiamond - 4, kRulerHeight + 2, 2 * kDiamond + 8, height() - kRulerHeight - 4);
    painter->drawRoundedRect(under, 3, 3);
  }
  const double r = k == current ? kDiamond + 1 : kDiamond;
  if (posed) {
    painter->setPen(QPen(QColor(30, 30, 30), 1));
    painter->setBrush(k == current ? QColor(240, 150, 30) : QColor(90, 90, 90));
  } else {
    painter->setPen(QPen(QColor(190, 50, 40), 2));
    painter->setBrush(QColor(255, 255, 255));
  }
  painter->drawPath(Diamond(c, r));
  if (k == dragged_) {  // where it would land
    painter->setPen(QColor(30, 30, 30));
    painter->drawText(QPointF(c.x() + r + 4, c.y() + 4), tr("frame %1").arg(drag_frame_));
  }
}

// The playhead: a line through both rows and its frame number on top.
void TimelineWidget::PaintPlayhead(QPainter* painter) const {
  const QColor blue(40, 100, 210);
  const double x = std::round(XOf(frame_)) + 0.5;
  painter->setPen(QPen(blue, 1.5));
  painter->drawLine(QPointF(x, 0), QPointF(x, height()));
  const QRect box = PlayheadBox();
  painter->setPen(Qt::NoPen);
  painter->setBrush(blue);
  painter->drawRoundedRect(box, 3, 3);
  painter->setPen(Qt::white);
  painter->drawText(box, Qt::AlignCenter, QString::number(frame_));
}

void TimelineWidget::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.setFont(RulerFont(font()));
  PaintRuler(&painter);
  // The keyframes: the current one and the one dragged last, on top.
  const int current = document_->current();
  for (int k = 0; k < static_cast<int>(document_->project().keyframes.size()); ++k) {
    if (k != current && k != dragged_) PaintMarker(&painter, k);
  }
  if (current >= 0) PaintMarker(&painter, current);
  if (dragged_ >= 0 && dragged_ != current) PaintMarker(&painter, dragged_);
  PaintPlayhead(&painter);
}

void TimelineWidget::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return;
  const int k = MarkerAt(event->position());
  if (k >= 0) {
    dragged_ = k;
    drag_frame_ = document_->project().keyframes[k].frame;
    setCursor(Qt::SizeHorCursor);
    emit frameChosen(drag_frame_);  // a press on a keyframe goes to it, as a click in the strip does
    update();
    return;
  }
  scrubbing_ = true;
  emit frameChosen(FrameAt(event->position().x()));
}

void TimelineWidget::mouseMoveEvent(QMouseEvent* event) {
  const io::Project& p = document_->project();
  if (dragged_ >= 0) {
    // Frames stay strictly increasing: between the neighbours' frames, as the spin box keeps them.
    const int n = static_cast<int>(p.keyframes.size());
    const int lo = dragged_ > 0 ? p.keyframes[dragged_ - 1].frame + 1 : 0;
    const int hi = dragged_ + 1 < n ? p.keyframes[dragged_ + 1].frame - 1 : kMaxAnimationFrames - 1;
    const int f = std::clamp(FrameAt(event->position().x()), lo, hi);
    if (f != drag_frame_) {
      drag_frame_ = f;
      update();
    }
    return;
  }
  if (scrubbing_) {
    const int f = FrameAt(event->position().x());
    if (f != frame_) emit frameChosen(f);
    return;
  }
  setCursor(MarkerAt(event->position()) >= 0 ? Qt::SizeHorCursor : Qt::ArrowCursor);
}

void TimelineWidget::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return;
  scrubbing_ = false;
  if (dragged_ < 0) return;
  const int k = dragged_, to = drag_frame_;
  dragged_ = -1;
  setCursor(Qt::SizeHorCursor);
  if (to != document_->project().keyframes[k].frame) {
    // One undo step for the whole drag; Edit refuses frames out of order, should the keys have changed meanwhile.
    document_->Edit(tr("Retime keyframe"), [k, to](io::Project& p) {
      p.keyframes[k].frame = to;
      return true;
    });
  }
  UpdateView();
  update();
  emit frameChosen(document_->project().keyframes[k].frame);  // the playhead stays on the keyframe
}

bool TimelineWidget::event(QEvent* event) {
  if (event->type() == QEvent::ToolTip) {
    auto* help = static_cast<QHelpEvent*>(event);
    const int k = MarkerAt(help->pos());
    if (k < 0) {
      QToolTip::showText(help->globalPos(), tr("Click or drag to go to a frame"), this);
    } else {
      const KeyframeResult& r = document_->evaluation().keyframes[k];
      QToolTip::showText(help->globalPos(),
                         tr("Keyframe %1 at frame %2: drag to retime").arg(k + 1).arg(MarkerFrame(k)) +
                             (r.posed ? QString() : "\n" + QString::fromStdString(r.problem)),
                         this);
    }
    return true;
  }
  return QWidget::event(event);
}

}  // namespace keysketch::app
