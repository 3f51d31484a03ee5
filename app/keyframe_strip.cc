#include "keyframe_strip.h"

#include <QCoreApplication>
#include <QDrag>
#include <QDragEnterEvent>
#include <QMimeData>
#include <QPainter>

namespace keysketch::app {
namespace {

const QString kMime = QStringLiteral("application/x-keysketch-keyframe");

// Which strip a drag came from: a drag between two windows, or two KeySketch processes, is not a move.
QByteArray Owner(const QObject* strip) {
  return QByteArray::number(QCoreApplication::applicationPid()) + ":" +
         QByteArray::number(reinterpret_cast<quintptr>(strip));
}

}  // namespace

KeyframeStrip::KeyframeStrip(QWidget* parent) : QListWidget(parent) {
  setViewMode(QListView::IconMode);
  setFlow(QListView::LeftToRight);
  setWrapping(false);
  setMovement(QListView::Static);  // the order is the document's; a drop asks for a move
  setDragEnabled(true);
  setAcceptDrops(true);
  setDropIndicatorShown(false);  // the strip draws its own line between thumbnails
  setDragDropMode(QAbstractItemView::DragDrop);
  viewport()->setAcceptDrops(true);  // drops land on the viewport, which a Static list view closes to them
}

QMimeData* KeyframeStrip::DragData(int row) const {
  auto* mime = new QMimeData;
  mime->setData(kMime, Owner(this) + ":" + QByteArray::number(row));
  return mime;
}

int KeyframeStrip::DraggedRow(const QMimeData* mime) const {
  if (!mime || !mime->hasFormat(kMime)) return -1;
  const QList<QByteArray> parts = mime->data(kMime).split(':');
  if (parts.size() != 3 || parts[0] + ":" + parts[1] != Owner(this)) return -1;
  bool ok = false;
  const int row = parts[2].toInt(&ok);
  return ok && row >= 0 && row < count() ? row : -1;
}

int KeyframeStrip::InsertBefore(const QPoint& at) const {
  for (int row = 0; row < count(); ++row) {
    if (at.x() < visualItemRect(item(row)).center().x()) return row;
  }
  return count();
}

int KeyframeStrip::DropRow(int from, const QPoint& at) const {
  const int before = InsertBefore(at);
  return before > from ? before - 1 : before;
}

void KeyframeStrip::startDrag(Qt::DropActions) {
  const int row = currentRow();
  if (row < 0) return;
  auto* drag = new QDrag(this);
  drag->setMimeData(DragData(row));
  const QPixmap picture = item(row)->icon().pixmap(iconSize());
  drag->setPixmap(picture);
  drag->setHotSpot(QPoint(picture.width() / 2, picture.height() / 2));
  drag->exec(Qt::MoveAction);  // the drop has moved it in the document already; nothing to remove here
}

void KeyframeStrip::dragEnterEvent(QDragEnterEvent* event) {
  if (DraggedRow(event->mimeData()) < 0) return event->ignore();  // files and the like: the window's
  event->setDropAction(Qt::MoveAction);
  event->accept();
}

void KeyframeStrip::dragMoveEvent(QDragMoveEvent* event) {
  if (DraggedRow(event->mimeData()) < 0) return event->ignore();
  event->setDropAction(Qt::MoveAction);
  event->accept();
  const int before = InsertBefore(event->position().toPoint());
  if (before != drop_before_) {
    drop_before_ = before;
    viewport()->update();
  }
}

void KeyframeStrip::dragLeaveEvent(QDragLeaveEvent* event) {
  drop_before_ = -1;
  viewport()->update();
  event->accept();
}

void KeyframeStrip::dropEvent(QDropEvent* event) {
  drop_before_ = -1;
  viewport()->update();
  const int from = DraggedRow(event->mimeData());
  if (from < 0) return event->ignore();
  event->setDropAction(Qt::MoveAction);
  event->accept();
  const int to = DropRow(from, event->position().toPoint());
  if (to != from) emit keyframeMoved(from, to);
}

void KeyframeStrip::paintEvent(QPaintEvent* event) {
  QListWidget::paintEvent(event);
  if (drop_before_ < 0 || count() == 0) return;
  // The insertion line between two thumbnails (or after the last).
  const QRect last = visualItemRect(item(count() - 1));
  const int x = drop_before_ < count() ? visualItemRect(item(drop_before_)).left() - 2 : last.right() + 2;
  QPainter painter(viewport());
  painter.setPen(QPen(QColor(40, 100, 210), 3));
  painter.drawLine(x, last.top(), x, last.bottom());
}

}  // namespace keysketch::app
