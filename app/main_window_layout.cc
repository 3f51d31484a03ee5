// MainWindow: the panels, and fitting them to the screen it opens on.
#include "main_window.h"

#include <QCheckBox>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QSlider>
#include <QSpinBox>
#include <QSplitter>
#include <QToolButton>
#include <QVBoxLayout>

#include "main_window_helpers.h"

namespace keysketch::app {

void MainWindow::FitToScreen() {
  // 1400 × 900 where there is room; on a smaller screen (1280 × 800) all of it within the screen's free area.
  const QScreen* screen = this->screen() ? this->screen() : QGuiApplication::primaryScreen();
  QSize size(1400, 900);
  if (screen) {
    const QRect free = screen->availableGeometry();
    size = size.boundedTo(free.size() - QSize(16, 48));  // room for the window manager's frame and title
  }
  resize(size.expandedTo(minimumSizeHint()));
}

void MainWindow::RestoreLayout() {
  const QSettings settings;
  if (settings.contains("window/geometry")) restoreGeometry(settings.value("window/geometry").toByteArray());
  main_splitter_->restoreState(settings.value("window/main_splitter").toByteArray());
  side_splitter_->restoreState(settings.value("window/side_splitter").toByteArray());
  // A layout saved on a larger screen is brought back within this one.
  if (const QScreen* screen = this->screen()) {
    const QRect free = screen->availableGeometry();
    if (!free.contains(frameGeometry())) {
      resize(size().boundedTo(free.size() - QSize(16, 48)));
      move(free.topLeft());
    }
  }
}

void MainWindow::SaveLayout() const {
  if (batch_) return;
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/main_splitter", main_splitter_->saveState());
  settings.setValue("window/side_splitter", side_splitter_->saveState());
}

void MainWindow::BuildLayout() {
  BuildKeyframeStrip();
  canvas_ = new CanvasWidget(&document_);
  main_splitter_ = new QSplitter;
  main_splitter_->addWidget(canvas_);
  main_splitter_->addWidget(BuildPosePanel());
  main_splitter_->setStretchFactor(0, 1);
  main_splitter_->setStretchFactor(1, 1);
  main_splitter_->setChildrenCollapsible(false);
  auto* main = new QVBoxLayout;
  main->addWidget(strip_);
  main->addWidget(main_splitter_, 1);
  main->addLayout(BuildTimelineRow());
  auto* central = new QWidget;
  central->setLayout(main);
  setCentralWidget(central);
  statusBar();
}

void MainWindow::BuildKeyframeStrip() {
  strip_ = new KeyframeStrip;
  strip_->setIconSize(QSize(72, 72));
  strip_->setFixedHeight(112);
  strip_->setSpacing(4);
  strip_->setContextMenuPolicy(Qt::ActionsContextMenu);
  connect(strip_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (!refreshing_ && row >= 0) document_.SetCurrent(row);
  });
  connect(strip_, &KeyframeStrip::keyframeMoved, this, &MainWindow::MoveKeyframe);
}

// The squashiness slider and its label, and the box to compare with the unoptimized poses.
QHBoxLayout* MainWindow::BuildSquashRow() {
  squash_ = new QSlider(Qt::Horizontal);
  squash_->setRange(0, 100);
  squash_->setToolTip(tr("Squashiness: 0 keeps every bone its length, 1 follows the drawn lengths"));
  squash_label_ = new QLabel;
  compare_ = new QCheckBox(tr("Show unoptimized"));
  compare_->setToolTip(tr("Compare with the poses before the keyframes were optimized together"));
  connect(squash_, &QSlider::valueChanged, this, [this](int v) {
    squash_label_->setText(tr("Squashiness %1").arg(v / 100.0, 0, 'f', 2));
    if (refreshing_) return;
    document_.Edit(
        tr("Squashiness"),
        [v](io::Project& p) {
          if (p.squashiness == v / 100.0) return false;
          p.squashiness = v / 100.0;
          return true;
        },
        kSquashMerge);
  });
  connect(compare_, &QCheckBox::toggled, this, &MainWindow::RefreshPoses);
  auto* row = new QHBoxLayout;
  row->addWidget(squash_label_);
  row->addWidget(squash_, 1);
  row->addWidget(compare_);
  return row;
}

// The suggestions under their label, scrolling.
QWidget* MainWindow::BuildSuggestions() {
  suggestions_ = new SuggestionStrip;
  connect(suggestions_, &SuggestionStrip::flipChosen, this, &MainWindow::AdoptFlip);
  auto* scroll = new QScrollArea;
  scroll->setWidget(suggestions_);
  scroll->setWidgetResizable(true);
  scroll->setMinimumHeight(110);
  auto* layout = new QVBoxLayout;
  layout->setContentsMargins(0, 0, 0, 0);
  suggestions_label_ = new QLabel;
  suggestions_label_->setWordWrap(true);
  layout->addWidget(suggestions_label_);
  layout->addWidget(scroll, 1);
  auto* widget = new QWidget;
  widget->setLayout(layout);
  return widget;
}

QWidget* MainWindow::BuildPosePanel() {
  front_ = new PoseView(&document_.skeleton(), /*orbit=*/false);
  front_->SetTitle(tr("Drawn view"));
  orbit_ = new PoseView(&document_.skeleton(), /*orbit=*/true);
  orbit_->SetTitle(tr("Orbit (drag to turn)"));
  QWidget* suggestions = BuildSuggestions();
  connect(orbit_, &PoseView::turned, suggestions_, &SuggestionStrip::SetViewAngles);
  connect(orbit_, &PoseView::turned, &document_, &Document::SetOrbit);
  // The pose views over the suggestions, the line between them dragged to give either more room; every part
  // keeps a size it can be used at, and the suggestions scroll.
  auto* views = new QHBoxLayout;
  views->setContentsMargins(0, 0, 0, 0);
  views->addWidget(front_);
  views->addWidget(orbit_);
  auto* poses = new QVBoxLayout;
  poses->setContentsMargins(0, 0, 0, 0);
  poses->addLayout(views, 1);
  poses->addLayout(BuildSquashRow());
  auto* poses_widget = new QWidget;
  poses_widget->setLayout(poses);
  side_splitter_ = new QSplitter(Qt::Vertical);
  side_splitter_->addWidget(poses_widget);
  side_splitter_->addWidget(suggestions);
  side_splitter_->setStretchFactor(0, 3);
  side_splitter_->setStretchFactor(1, 2);
  side_splitter_->setChildrenCollapsible(false);
  return side_splitter_;
}

QHBoxLayout* MainWindow::BuildTimelineRow() {
  play_button_ = new QToolButton;
  play_button_->setText(tr("Play"));
  connect(play_button_, &QToolButton::clicked, this, [this] { SetPlaying(!playing()); });
  timeline_ = new TimelineWidget(&document_);
  connect(timeline_, &TimelineWidget::frameChosen, this, &MainWindow::SetFrame);
  frame_label_ = new QLabel;
  frame_label_->setMinimumWidth(130);
  loop_ = new QCheckBox(tr("Loop"));
  loop_->setChecked(true);
  key_frame_ = new QSpinBox;
  key_frame_->setPrefix(tr("keyframe at frame "));
  key_frame_->setToolTip(tr("The frame of the current keyframe (between its neighbours')"));
  connect(key_frame_, &QSpinBox::valueChanged, this, [this](int f) {
    const int k = document_.current();
    if (refreshing_ || k < 0) return;
    document_.Edit(tr("Set keyframe frame"), [k, f](io::Project& p) {
      if (p.keyframes[k].frame == f) return false;
      p.keyframes[k].frame = f;
      return true;  // Edit refuses frames out of order
    });
    SetFrame(document_.project().keyframes[k].frame);
  });
  auto* timeline_row = new QHBoxLayout;
  timeline_row->addWidget(play_button_);
  timeline_row->addWidget(timeline_, 1);
  timeline_row->addWidget(frame_label_);
  timeline_row->addWidget(loop_);
  timeline_row->addWidget(key_frame_);
  return timeline_row;
}

}  // namespace keysketch::app
