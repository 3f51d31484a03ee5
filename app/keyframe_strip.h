// The keyframe strip: one thumbnail per keyframe, left to right. A thumbnail dragged to another place moves that
// drawing there (keyframeMoved); the strip itself is rebuilt from the document, so it never holds an order the
// project does not. Drops of anything else (files) go on to the window.
#pragma once

#include <QListWidget>

class QMimeData;

namespace keysketch::app {

class KeyframeStrip : public QListWidget {
  Q_OBJECT

 public:
  explicit KeyframeStrip(QWidget* parent = nullptr);

  // What a drag of `row` carries: the row, and which strip of which process it came from.
  QMimeData* DragData(int row) const;
  // The row a drop at `at` (viewport coordinates) moves the dragged keyframe to, counting it out first.
  int DropRow(int from, const QPoint& at) const;

 signals:
  void keyframeMoved(int from, int to);

 protected:
  void startDrag(Qt::DropActions actions) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dragMoveEvent(QDragMoveEvent* event) override;
  void dragLeaveEvent(QDragLeaveEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void paintEvent(QPaintEvent* event) override;

 private:
  int DraggedRow(const QMimeData* mime) const;  // -1 when the drag is not one of this strip's thumbnails
  int InsertBefore(const QPoint& at) const;     // the row a drop at `at` goes in front of (count() at the end)

  int drop_before_ = -1;  // where the insertion line is drawn while a thumbnail is dragged over the strip
};

}  // namespace keysketch::app
