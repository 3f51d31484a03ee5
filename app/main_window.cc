#include "main_window.h"

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QClipboard>
#include <QCloseEvent>
#include <QDir>
#include <QDragEnterEvent>
#include <QEventLoop>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QListWidget>
#include <QLocale>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressDialog>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QSlider>
#include <QSpinBox>
#include <QSplitter>
#include <QStandardPaths>
#include <QStatusBar>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include "keysketch/io/atomic_file.h"
#include "keysketch/io/bvh_export.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/gltf_export.h"
#include "keysketch/io/inbetween.h"
#include "keysketch/io/project_file.h"
#include "keysketch/label/labeling.h"
#include "keysketch/retarget/character.h"
#include "keysketch/scan/scan.h"
#include "keysketch/version.h"
#include "onion_skin_menu.h"
#include "page_reader.h"
#include "template_menu.h"

namespace keysketch::app {
namespace {

constexpr int kFrameStep = 12;   // a new keyframe comes this many frames after the last
constexpr int kSquashMerge = 1;  // slider ticks merge into one undo step
constexpr int kMaxRecent = 8;

std::string Std(const QString& s) { return s.toStdString(); }
QString Q(const std::string& s) { return QString::fromStdString(s); }

// A keyframe at `frame` holding a figure read from a file, a scan or the clipboard: each bone its own stroke.
io::ProjectKeyframe KeyframeOf(Figure figure, int frame) {
  io::ProjectKeyframe k;
  k.frame = frame;
  for (size_t b = 0; b < figure.bones.size(); ++b) k.bone_strokes.push_back(static_cast<int>(b));
  k.figure = std::move(figure);
  return k;
}

// A small picture of a drawn figure for the keyframe strip.
QPixmap FigureIcon(const Figure& figure, bool posed) {
  QPixmap pixmap(72, 72);
  pixmap.fill(Qt::white);
  if (figure.joints_px.empty()) return pixmap;
  Eigen::Vector2d lo = figure.joints_px[0], hi = lo;
  for (const Eigen::Vector2d& p : figure.joints_px) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double s = 60 / std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1.0});
  const Eigen::Vector2d c = (lo + hi) / 2;
  QPainter painter(&pixmap);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.setPen(QPen(posed ? QColor(30, 30, 30) : QColor(170, 60, 40), 2, Qt::SolidLine, Qt::RoundCap));
  for (auto [a, b] : figure.bones) {
    const Eigen::Vector2d p = (figure.joints_px[a] - c) * s, q = (figure.joints_px[b] - c) * s;
    painter.drawLine(QPointF(36 + p.x(), 36 + p.y()), QPointF(36 + q.x(), 36 + q.y()));
  }
  return pixmap;
}

}  // namespace

MainWindow::MainWindow(QString template_dir, QWidget* parent)
    : QMainWindow(parent), document_(std::move(template_dir)), autosave_(AutosaveFolder()) {
  prompt_ = [this](const QString& question) {
    if (QGuiApplication::platformName() == "offscreen") return Recovery::kNotAsked;  // no one to answer
    return QMessageBox::question(this, tr("KeySketch"), question, QMessageBox::Yes | QMessageBox::No) ==
                   QMessageBox::Yes
               ? Recovery::kRecover
               : Recovery::kDiscard;
  };
  setAcceptDrops(true);
  BuildLayout();
  BuildActions();
  connect(&document_, &Document::changed, this, &MainWindow::Refresh);
  connect(&document_, &Document::currentChanged, this, [this](int k) {
    if (k >= 0 && KeyframeAtFrame(frame_) != k) SetFrame(document_.project().keyframes[k].frame);
    Refresh();
  });
  connect(&document_, &Document::pathChanged, this, &MainWindow::RefreshTitle);
  connect(document_.undo_stack(), &QUndoStack::cleanChanged, this, &MainWindow::RefreshTitle);
  // The timer ticks several times a frame and each tick shows the frame whose time it is, so a late tick shows
  // its frame late by a few milliseconds, not by a whole frame.
  play_timer_.setTimerType(Qt::PreciseTimer);
  connect(&play_timer_, &QTimer::timeout, this, [this] {
    const double fps = document_.project().fps;
    int next = play_from_ + static_cast<int>(std::floor(play_clock_.nsecsElapsed() * 1e-9 * fps));
    if (next == frame_) return;
    if (next > FrameRangeEnd()) {
      if (frame_ < FrameRangeEnd()) {
        next = FrameRangeEnd();  // the last frame is always shown
      } else if (!loop_->isChecked()) {
        return SetPlaying(false);
      } else {
        play_from_ = next = document_.project().keyframes.empty() ? 0 : document_.project().keyframes.front().frame;
        play_clock_.start();
      }
    } else if (next > frame_ + 1) {
      frames_dropped_ += next - frame_ - 1;
    }
    ShowFrame(next);
  });
  autosave_timer_.setInterval(30'000);
  connect(&autosave_timer_, &QTimer::timeout, this, &MainWindow::WriteAutosave);
  autosave_timer_.start();
  Refresh();
  FitToScreen();
}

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
  strip_ = new KeyframeStrip;
  strip_->setIconSize(QSize(72, 72));
  strip_->setFixedHeight(112);
  strip_->setSpacing(4);
  strip_->setContextMenuPolicy(Qt::ActionsContextMenu);
  connect(strip_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (!refreshing_ && row >= 0) document_.SetCurrent(row);
  });
  connect(strip_, &KeyframeStrip::keyframeMoved, this, &MainWindow::MoveKeyframe);

  canvas_ = new CanvasWidget(&document_);
  front_ = new PoseView(&document_.skeleton(), /*orbit=*/false);
  front_->SetTitle(tr("Drawn view"));
  orbit_ = new PoseView(&document_.skeleton(), /*orbit=*/true);
  orbit_->SetTitle(tr("Orbit (drag to turn)"));
  suggestions_ = new SuggestionStrip;
  connect(suggestions_, &SuggestionStrip::flipChosen, this, &MainWindow::AdoptFlip);
  connect(orbit_, &PoseView::turned, suggestions_, &SuggestionStrip::SetViewAngles);
  connect(orbit_, &PoseView::turned, &document_, &Document::SetOrbit);
  auto* scroll = new QScrollArea;
  scroll->setWidget(suggestions_);
  scroll->setWidgetResizable(true);
  scroll->setMinimumHeight(110);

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

  // The pose views over the suggestions, the line between them dragged to give either more room; every part
  // keeps a size it can be used at, and the suggestions scroll.
  auto* views = new QHBoxLayout;
  views->setContentsMargins(0, 0, 0, 0);
  views->addWidget(front_);
  views->addWidget(orbit_);
  auto* squash_row = new QHBoxLayout;
  squash_row->addWidget(squash_label_);
  squash_row->addWidget(squash_, 1);
  squash_row->addWidget(compare_);
  auto* poses = new QVBoxLayout;
  poses->setContentsMargins(0, 0, 0, 0);
  poses->addLayout(views, 1);
  poses->addLayout(squash_row);
  auto* poses_widget = new QWidget;
  poses_widget->setLayout(poses);
  auto* suggestions = new QVBoxLayout;
  suggestions->setContentsMargins(0, 0, 0, 0);
  suggestions_label_ = new QLabel;
  suggestions_label_->setWordWrap(true);
  suggestions->addWidget(suggestions_label_);
  suggestions->addWidget(scroll, 1);
  auto* suggestions_widget = new QWidget;
  suggestions_widget->setLayout(suggestions);
  side_splitter_ = new QSplitter(Qt::Vertical);
  side_splitter_->addWidget(poses_widget);
  side_splitter_->addWidget(suggestions_widget);
  side_splitter_->setStretchFactor(0, 3);
  side_splitter_->setStretchFactor(1, 2);
  side_splitter_->setChildrenCollapsible(false);

  main_splitter_ = new QSplitter;
  QSplitter* splitter = main_splitter_;
  splitter->addWidget(canvas_);
  splitter->addWidget(side_splitter_);
  splitter->setStretchFactor(0, 1);
  splitter->setStretchFactor(1, 1);
  splitter->setChildrenCollapsible(false);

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

  auto* main = new QVBoxLayout;
  main->addWidget(strip_);
  main->addWidget(splitter, 1);
  main->addLayout(timeline_row);
  auto* central = new QWidget;
  central->setLayout(main);
  setCentralWidget(central);
  statusBar();
}

void MainWindow::BuildActions() {
  auto add = [this](QMenu* menu, const QString& text, const QKeySequence& key, auto slot) {
    QAction* action = menu->addAction(text);
    if (!key.isEmpty()) {
      action->setShortcut(key);
      shortcut_actions_.append(action);
    }
    connect(action, &QAction::triggered, this, slot);
    addAction(action);  // shortcuts work with the menu bar hidden too
    return action;
  };
  QMenu* file = menuBar()->addMenu(tr("&File"));
  add(file, tr("&New project"), QKeySequence::New, [this] {
    if (!ConfirmDiscard()) return;
    autosave_.Discard();
    (void)document_.Reset(io::Project{}, QString());
    SetFrame(0);
  });
  add(file, tr("&Open…"), QKeySequence::Open, [this] {
    if (!ConfirmDiscard()) return;
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Open project"), DialogFolder(), tr("KeySketch projects (*.keysketch)"));
    if (!path.isEmpty()) OpenProject(path);
  });
  recent_menu_ = file->addMenu(tr("Open &recent"));
  add(file, tr("&Save"), QKeySequence::Save, [this] {
    QString path = document_.path();
    if (path.isEmpty())
      path = QFileDialog::getSaveFileName(this, tr("Save project"), DialogFolder(),
                                          tr("KeySketch projects (*.keysketch)"));
    if (!path.isEmpty()) SaveProject(path);
  });
  add(file, tr("Save &as…"), QKeySequence::SaveAs, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Save project"),
                                                      document_.path().isEmpty() ? DialogFolder() : document_.path(),
                                                      tr("KeySketch projects (*.keysketch)"));
    if (!path.isEmpty()) SaveProject(path);
  });
  file->addSeparator();
  add(file, tr("&Import scans or photos…"), QKeySequence(tr("Ctrl+I")), [this] {
    const QStringList paths = QFileDialog::getOpenFileNames(this, tr("Import drawn pages"), DialogFolder(),
                                                            tr("Images (*.png *.jpg *.jpeg *.tif *.tiff *.bmp)"));
    if (!paths.isEmpty()) ImportImages(paths);
  });
  add(file, tr("Import &figure files…"), QKeySequence(), [this] {
    const QStringList paths =
        QFileDialog::getOpenFileNames(this, tr("Import figure files"), DialogFolder(), tr("Figures (*.json)"));
    if (!paths.isEmpty()) ImportFigures(paths);
  });
  add(file, tr("&Export animation…"), QKeySequence(tr("Ctrl+E")), [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Export animation"), DialogFolder(),
                                                      tr("glTF binary (*.glb);;glTF (*.gltf);;BVH (*.bvh)"));
    if (path.isEmpty()) return;
    // The frame rate and range; tests and batch runs (offscreen) export with the project's.
    std::optional<ExportOptions> options = ExportOptions{};
    if (QGuiApplication::platformName() != "offscreen") options = ExportDialog::Ask(document_, this);
    if (options) ExportAnimation(path, *options);
  });
  add(file, tr("&Character…"), QKeySequence(), [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Show and export on a character"), DialogFolder(),
                                                      tr("Characters (*.glb *.gltf *.bvh)"));
    if (!path.isEmpty()) ChooseCharacter(path);
  });
  character_map_ = add(file, tr("Character's &bone map…"), QKeySequence(), [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Map the character's bones with"), DialogFolder(),
                                                      tr("Bone maps (*.json)"));
    if (!path.isEmpty()) ChooseCharacter(Q(document_.project().character), path);
  });
  add(file, tr("&No character"), QKeySequence(), [this] { ChooseCharacter(QString()); });
  add(file, tr("Largest &page to read…"), QKeySequence(), [this] {
    // The scan reader refuses bigger pages before decoding them (docs/limits.md); an A3 page at 600 dpi is 70 MP.
    bool ok = false;
    const int megapixels = QInputDialog::getInt(this, tr("Largest page to read"),
                                                tr("Pages with more pixels than this are refused before they are read "
                                                   "(megapixels; an A4 page at 600 dpi is 35, A3 70):"),
                                                static_cast<int>(MaxPagePixels() / 1'000'000), 1, 1000, 10, &ok);
    if (ok && !batch_) QSettings().setValue("scan/max_megapixels", megapixels);
  });
  file->addSeparator();
  add(file, tr("&Quit"), QKeySequence::Quit, [this] { close(); });

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  QAction* undo = document_.undo_stack()->createUndoAction(this, tr("&Undo"));
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = document_.undo_stack()->createRedoAction(this, tr("&Redo"));
  redo->setShortcuts({QKeySequence(tr("Ctrl+Shift+Z")), QKeySequence(tr("Ctrl+Y"))});
  edit->addAction(undo);
  edit->addAction(redo);
  addAction(undo);
  addAction(redo);
  shortcut_actions_ << undo << redo;
  edit->addSeparator();
  add(edit, tr("&Copy figure"), QKeySequence::Copy, [this] { CopyFigure(); });
  add(edit, tr("&Paste figure as a new keyframe"), QKeySequence::Paste, [this] { PasteFigure(); });
  edit->addSeparator();
  auto tool = [this, edit, add](const QString& text, const QKeySequence& key, CanvasWidget::Tool t) {
    QAction* a = add(edit, text, key, [this, t] { canvas_->SetTool(t); });
    a->setCheckable(true);
    a->setChecked(canvas_->tool() == t);
    connect(canvas_, &CanvasWidget::toolChanged, a, [a, t](CanvasWidget::Tool now) { a->setChecked(now == t); });
    return a;
  };
  QAction* draw = tool(tr("&Draw strokes"), QKeySequence(tr("P")), CanvasWidget::Tool::kDraw);
  QAction* move = tool(tr("&Move joints"), QKeySequence(tr("Q")), CanvasWidget::Tool::kMove);
  QAction* erase = tool(tr("&Erase strokes"), QKeySequence(tr("E")), CanvasWidget::Tool::kErase);

  QMenu* keyframe = menuBar()->addMenu(tr("&Keyframe"));
  QAction* add_key = add(keyframe, tr("&New keyframe"), QKeySequence(tr("Ctrl+K")), [this] { NewKeyframe(); });
  QAction* delete_key =
      add(keyframe, tr("&Delete keyframe"), QKeySequence(tr("Ctrl+Shift+Del")), [this] { DeleteKeyframe(); });
  QAction* earlier = add(keyframe, tr("Move &earlier"), QKeySequence(tr("Ctrl+[")),
                         [this] { MoveKeyframe(document_.current(), document_.current() - 1); });
  QAction* later = add(keyframe, tr("Move &later"), QKeySequence(tr("Ctrl+]")),
                       [this] { MoveKeyframe(document_.current(), document_.current() + 1); });
  add(keyframe, tr("&Turn around (left and right swapped)"), QKeySequence(tr("T")), [this] { TurnAround(); });
  add(keyframe, tr("&Clear pinned bones"), QKeySequence(), [this] {
    const int k = document_.current();
    if (k < 0) return;
    document_.Edit(tr("Clear pins"), [k](io::Project& p) {
      if (p.keyframes[k].pins.empty()) return false;
      p.keyframes[k].pins.clear();
      return true;
    });
  });
  strip_->addActions({add_key, delete_key, earlier, later});

  AddTemplateMenu(menuBar(), statusBar(), &document_);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  lightbox_action_ = add(view, tr("&Onion skin"), QKeySequence(tr("O")), [this](bool on) { canvas_->SetLightbox(on); });
  lightbox_action_->setCheckable(true);
  lightbox_action_->setChecked(canvas_->lightbox());
  canvas_->SetOnionSkin(ReadOnionSkin());
  AddOnionSkinMenu(view, canvas_, [this] {
    lightbox_action_->setChecked(canvas_->lightbox());
    if (!batch_) WriteOnionSkin(canvas_->onion_skin());  // batch runs leave the settings alone
  });
  add(view, tr("Show &unoptimized poses"), QKeySequence(tr("U")), [this] { compare_->toggle(); });
  view->addSeparator();
  const auto centre = [this] { return QPointF(canvas_->width() / 2.0, canvas_->height() / 2.0); };
  add(view, tr("Zoom &in (wheel)"), QKeySequence(tr("=")), [this, centre] { canvas_->ZoomAbout(centre(), 1.25); });
  add(view, tr("Zoom &out (wheel)"), QKeySequence(tr("-")), [this, centre] { canvas_->ZoomAbout(centre(), 0.8); });
  add(view, tr("&Frame the figure"), QKeySequence(tr("F")), [this] { canvas_->FitFigure(); });
  add(view, tr("&Whole page (middle drag pans)"), QKeySequence(tr("Home")), [this] { canvas_->ResetView(); });

  QMenu* play = menuBar()->addMenu(tr("&Playback"));
  add(play, tr("&Play / pause"), QKeySequence(tr("Ctrl+Return")), [this] { SetPlaying(!playing()); });
  add(play, tr("Previous frame"), QKeySequence(tr(",")), [this] { StepFrame(-1); });
  add(play, tr("Next frame"), QKeySequence(tr(".")), [this] { StepFrame(+1); });
  add(play, tr("Previous keyframe"), QKeySequence(tr("Alt+,")), [this] { StepKeyframe(-1); });
  add(play, tr("Next keyframe"), QKeySequence(tr("Alt+.")), [this] { StepKeyframe(+1); });
  add(play, tr("&Loop"), QKeySequence(tr("L")), [this] { loop_->toggle(); });

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  add(help, tr("&Shortcuts"), QKeySequence::HelpContents, [this] {
    QMessageBox box(QMessageBox::NoIcon, tr("KeySketch shortcuts"), ShortcutTable(), QMessageBox::Close, this);
    box.setTextFormat(Qt::RichText);
    box.exec();
  });
  add(help, tr("&About KeySketch"), QKeySequence(), [this] {
    QMessageBox::about(this, tr("About KeySketch"),
                       tr("KeySketch %1\n\nKeySketch turns drawn stick figures into 3D keyframe animation.\n"
                          "Method: Davis et al., A Sketching Interface for Articulated Figure Animation (2003).")
                           .arg(KEYSKETCH_VERSION));
  });

  QToolBar* bar = addToolBar(tr("Tools"));
  bar->setMovable(false);
  bar->addAction(add_key);
  bar->addSeparator();
  bar->addAction(draw);
  bar->addAction(move);
  bar->addAction(erase);
  bar->addSeparator();
  bar->addAction(lightbox_action_);
  // The toolbar's own undo and redo: fixed names, so the bar does not change width with each command's name.
  QAction* bar_undo = bar->addAction(tr("Undo"), document_.undo_stack(), &QUndoStack::undo);
  QAction* bar_redo = bar->addAction(tr("Redo"), document_.undo_stack(), &QUndoStack::redo);
  bar_undo->setEnabled(false);
  bar_redo->setEnabled(false);
  connect(document_.undo_stack(), &QUndoStack::canUndoChanged, bar_undo, &QAction::setEnabled);
  connect(document_.undo_stack(), &QUndoStack::canRedoChanged, bar_redo, &QAction::setEnabled);
  connect(document_.undo_stack(), &QUndoStack::undoTextChanged, bar_undo,
          [bar_undo](const QString& text) { bar_undo->setToolTip(tr("Undo %1").arg(text)); });
  RebuildRecentMenu();
}

QString MainWindow::ShortcutTable() const {
  QString html = "<table cellspacing=4>";
  for (QAction* a : shortcut_actions_) {
    QString text = a->text();
    text.remove('&');
    text.remove(QChar(0x2026));
    html += "<tr><td><b>" + a->shortcut().toString(QKeySequence::NativeText).toHtmlEscaped() + "</b></td><td>" +
            text.toHtmlEscaped() + "</td></tr>";
  }
  html += "<tr><td><b>Right-click a joint</b></td><td>Next labeling there</td></tr>";
  html += "<tr><td><b>Click a suggestion</b></td><td>Flip that bone (pins it)</td></tr>";
  return html + "</table>";
}

void MainWindow::Refresh() {
  refreshing_ = true;
  const io::Project& p = document_.project();
  front_->SetSkeleton(&document_.skeleton());
  orbit_->SetSkeleton(&document_.skeleton());
  const QString character = QFileInfo(Q(p.character)).fileName();
  orbit_->SetTitle(character.isEmpty()     ? tr("Orbit (drag to turn)")
                   : document_.character() ? tr("Orbit · %1").arg(character)
                                           : tr("Orbit · %1 does not load").arg(character));
  character_map_->setEnabled(!p.character.empty());
  orbit_->SetAngles(p.orbit_yaw_deg, p.orbit_pitch_deg);
  suggestions_->SetViewAngles(p.orbit_yaw_deg, p.orbit_pitch_deg);
  squash_->setValue(static_cast<int>(std::lround(p.squashiness * 100)));
  squash_label_->setText(tr("Squashiness %1").arg(p.squashiness, 0, 'f', 2));
  squash_->setEnabled(p.optimize);
  timeline_->SetFrame(frame_);
  const int k = document_.current();
  key_frame_->setEnabled(k >= 0);
  if (k >= 0) {
    key_frame_->setRange(k > 0 ? p.keyframes[k - 1].frame + 1 : 0, k + 1 < static_cast<int>(p.keyframes.size())
                                                                       ? p.keyframes[k + 1].frame - 1
                                                                       : io::kMaxAnimationFrames - 1);
    key_frame_->setValue(p.keyframes[k].frame);
  }
  RefreshStrip();
  refreshing_ = false;
  RefreshPoses();
  RefreshTitle();
  const std::string& message = document_.evaluation().optimizer_message;
  if (!message.empty()) ShowStatus(Q(message));
}

void MainWindow::RefreshStrip() {
  const io::Project& p = document_.project();
  const ShotResult& e = document_.evaluation();
  // The items are updated in place, not made anew: a press on a thumbnail makes it current, which refreshes the
  // strip, and the drag that may follow needs the pressed item still there.
  const int count = static_cast<int>(p.keyframes.size());
  while (strip_->count() > count) delete strip_->takeItem(strip_->count() - 1);
  while (strip_->count() < count) strip_->addItem(new QListWidgetItem);
  strip_icons_.resize(count);
  for (int k = 0; k < count; ++k) {
    QListWidgetItem* item = strip_->item(k);
    // Drawn again only when its figure or posed state changed (a click on a suggestion changes neither).
    StripIcon drawn{p.keyframes[k].figure, e.keyframes[k].posed};
    if (!(strip_icons_[k] && strip_icons_[k]->posed == drawn.posed &&
          strip_icons_[k]->figure.joints_px == drawn.figure.joints_px &&
          strip_icons_[k]->figure.bones == drawn.figure.bones)) {
      item->setIcon(QIcon(FigureIcon(drawn.figure, drawn.posed)));
      strip_icons_[k] = std::move(drawn);
    }
    item->setText(tr("%1 · f%2").arg(k + 1).arg(p.keyframes[k].frame));
    item->setToolTip(e.keyframes[k].posed
                         ? tr("%1 poses within the limits").arg(e.keyframes[k].keyframe.search.valid_count)
                         : Q(e.keyframes[k].problem));
  }
  strip_->setCurrentRow(document_.current());
}

void MainWindow::RefreshPoses() {
  const ShotResult& e = document_.evaluation();
  const io::Project& p = document_.project();
  const bool unoptimized = compare_->isChecked();
  std::vector<Eigen::Vector3d> joints;
  const int at_key = KeyframeAtFrame(frame_);
  if (at_key >= 0 && e.keyframes[at_key].posed) {
    joints = unoptimized ? e.keyframes[at_key].chosen : e.keyframes[at_key].optimized;
  } else if (e.animation) {
    joints = io::JointPositions(e.animation->skeleton, io::SampleAnimation(*e.animation, frame_));
  }
  // Framed on the pose at hand: a keyframe being edited alone, so it fills the view; while playing or between
  // keys, the posed keys on either side as well, so the figure neither leaves the view nor zooms every frame.
  std::vector<const std::vector<Eigen::Vector3d>*> framing = {&joints};
  if (playing() || at_key < 0 || !e.keyframes[at_key].posed) {
    int before = -1, after = -1;
    for (size_t k = 0; k < e.keyframes.size(); ++k) {
      if (!e.keyframes[k].posed) continue;
      if (p.keyframes[k].frame <= frame_) before = static_cast<int>(k);
      if (p.keyframes[k].frame > frame_ && after < 0) after = static_cast<int>(k);
    }
    for (int k : {before, after}) {
      if (k >= 0) framing.push_back(&e.keyframes[k].optimized);
    }
  }
  std::vector<Eigen::Vector3d> frame_joints;
  for (const auto* pose : framing) frame_joints.insert(frame_joints.end(), pose->begin(), pose->end());
  front_->SetPose(joints, frame_joints);
  // The orbit view shows the character, when there is one, framed on it in the same poses.
  std::optional<retarget::PosedCharacter> posed;
  const retarget::CharacterPoser* character = document_.character();
  if (character && !joints.empty()) {
    for (const auto* pose : framing) {
      Result<retarget::PosedCharacter> at = character->Pose(*pose);
      if (!at) break;
      for (const auto& bone : at->bones) frame_joints.push_back(bone.to);
      frame_joints.insert(frame_joints.end(), at->vertices.begin(), at->vertices.end());
      if (pose == &joints) posed = std::move(*at);
    }
  }
  orbit_->SetPose(joints, frame_joints);
  orbit_->SetCharacter(std::move(posed));
  const int k = document_.current();
  const KeyframeResult* result = k >= 0 ? &e.keyframes[k] : nullptr;
  suggestions_->SetSuggestions(&document_.skeleton(), result,
                               k >= 0 ? document_.project().keyframes[k].pins : BonePins{}, orbit_->style());
  // When every pose of the labeling breaks a joint limit, all is grey: say why and what to try.
  if (result && result->posed && result->keyframe.search.valid_count == 0) {
    suggestions_label_->setText(
        tr("<span style='color:#b03020'>No pose of this labeling keeps within the joint limits, "
           "so every suggestion is grey. Right-click a joint for another labeling, or check "
           "the drawing for a joint in the wrong place.</span>"));
  } else {
    suggestions_label_->setText(tr("Suggestions: click one to flip that bone"));
  }
  frame_label_->setText(at_key >= 0 ? tr("frame %1 (key %2)").arg(frame_).arg(at_key + 1) : tr("frame %1").arg(frame_));
}

void MainWindow::RefreshTitle() {
  const QString name = document_.path().isEmpty() ? tr("Untitled") : QFileInfo(document_.path()).fileName();
  setWindowTitle(name + (document_.modified() ? "*" : "") + " — KeySketch");
}

int MainWindow::FrameRangeEnd() const {
  const io::Project& p = document_.project();
  return p.keyframes.empty() ? 0 : p.keyframes.back().frame;
}

int MainWindow::KeyframeAtFrame(int frame) const {
  const io::Project& p = document_.project();
  for (size_t k = 0; k < p.keyframes.size(); ++k) {
    if (p.keyframes[k].frame == frame) return static_cast<int>(k);
  }
  return -1;
}

void MainWindow::SetFrame(int frame) {
  ShowFrame(frame);
  // Scrubbed while playing: playback goes on from there.
  play_from_ = frame_;
  play_clock_.start();
}

void MainWindow::ShowFrame(int frame) {
  const io::Project& p = document_.project();
  if (!p.keyframes.empty()) frame = std::clamp(frame, p.keyframes.front().frame, FrameRangeEnd());
  frame_ = frame;
  timeline_->SetFrame(frame_);
  const int k = KeyframeAtFrame(frame_);
  if (k >= 0 && k != document_.current()) document_.SetCurrent(k);  // its own signal refreshes
  RefreshPoses();
}

void MainWindow::SetPlaying(bool play) {
  if (play == playing()) return;
  if (play) {
    if (frame_ >= FrameRangeEnd() && !document_.project().keyframes.empty())
      SetFrame(document_.project().keyframes.front().frame);
    play_from_ = frame_;
    frames_dropped_ = 0;
    play_clock_.start();
    play_timer_.start(std::max(1, static_cast<int>(250 / document_.project().fps)));
  } else {
    play_timer_.stop();
  }
  play_button_->setText(play ? tr("Pause") : tr("Play"));
}

void MainWindow::StepFrame(int delta) { SetFrame(frame_ + delta); }

void MainWindow::StepKeyframe(int delta) {
  const io::Project& p = document_.project();
  if (p.keyframes.empty()) return;
  int target = -1;
  if (delta > 0) {
    for (size_t k = 0; k < p.keyframes.size() && target < 0; ++k) {
      if (p.keyframes[k].frame > frame_) target = static_cast<int>(k);
    }
  } else {
    for (int k = static_cast<int>(p.keyframes.size()) - 1; k >= 0 && target < 0; --k) {
      if (p.keyframes[k].frame < frame_) target = k;
    }
  }
  if (target >= 0) SetFrame(p.keyframes[target].frame);
}

void MainWindow::NewKeyframe() {
  const int count = static_cast<int>(document_.project().keyframes.size());
  if (count >= io::kMaxProjectKeyframes)
    return ShowError(tr("A project holds at most %1 keyframes").arg(io::kMaxProjectKeyframes));
  const int at = document_.current() + 1;  // after the current one
  document_.Edit(tr("New keyframe"), [at](io::Project& p) {
    io::ProjectKeyframe k;
    const int before = at > 0 ? p.keyframes[at - 1].frame : -kFrameStep;
    k.frame = before + kFrameStep;
    if (at < static_cast<int>(p.keyframes.size()) && p.keyframes[at].frame <= k.frame) {
      for (size_t i = at; i < p.keyframes.size(); ++i) p.keyframes[i].frame += kFrameStep;  // make room
    }
    p.keyframes.insert(p.keyframes.begin() + at, std::move(k));
    return true;
  });
  document_.SetCurrent(at);
}

void MainWindow::DeleteKeyframe() {
  const int k = document_.current();
  if (k < 0) return;
  document_.Edit(tr("Delete keyframe"), [k](io::Project& p) {
    p.keyframes.erase(p.keyframes.begin() + k);
    return true;
  });
}

void MainWindow::MoveKeyframe(int from, int to) {
  const int count = static_cast<int>(document_.project().keyframes.size());
  if (from < 0 || from >= count || to < 0 || to >= count || to == from) return;
  // The drawing (with its labeling and pins) goes to its new place; the frames stay in order where they are, so
  // the timing is kept and only what is drawn at each key changes.
  const QString text = to == from - 1   ? tr("Move keyframe earlier")
                       : to == from + 1 ? tr("Move keyframe later")
                                        : tr("Move keyframe %1 to %2").arg(from + 1).arg(to + 1);
  document_.Edit(text, [from, to](io::Project& p) {
    std::vector<int> frames;
    for (const io::ProjectKeyframe& k : p.keyframes) frames.push_back(k.frame);
    io::ProjectKeyframe moved = std::move(p.keyframes[from]);
    p.keyframes.erase(p.keyframes.begin() + from);
    p.keyframes.insert(p.keyframes.begin() + to, std::move(moved));
    for (size_t k = 0; k < frames.size(); ++k) p.keyframes[k].frame = frames[k];
    return true;
  });
  document_.SetCurrent(to);
}

void MainWindow::TurnAround() {
  const int k = document_.current();
  if (k < 0 || !document_.evaluation().keyframes[k].posed) return;
  const Keyframe& key = document_.evaluation().keyframes[k].keyframe;
  const int turned = TurnedAroundIndex(document_.skeleton(), key.labelings, key.labeling);
  if (turned < 0) {
    ShowStatus(tr("Template %1 has no left and right to swap").arg(Q(document_.skeleton().name)));
    return;
  }
  // The keyframes after it are labeled closest to it, so the turn carries on to them.
  const Labeling labeling = key.labelings[turned];
  document_.Edit(tr("Turn around"), [&](io::Project& p) {
    p.keyframes[k].labeling = labeling;
    p.keyframes[k].pins = TurnedAroundPins(document_.skeleton(), p.keyframes[k].pins);
    return true;
  });
}

void MainWindow::AdoptFlip(int bone) {
  const int k = document_.current();
  if (k < 0 || !document_.evaluation().keyframes[k].posed) return;
  const Keyframe& key = document_.evaluation().keyframes[k].keyframe;
  const bool toward = key.search.flips[bone].pose.signs[bone];
  const int bones = document_.skeleton().bone_count();
  document_.Edit(tr("Flip %1").arg(Q(document_.skeleton().bones[bone].name)), [=](io::Project& p) {
    BonePins& pins = p.keyframes[k].pins;
    if (pins.empty()) pins.assign(bones, Pin::kFree);
    pins[bone] = toward ? Pin::kToward : Pin::kAway;
    return true;
  });
}

bool MainWindow::OpenProject(const QString& path) {
  const std::optional<Autosave::Orphan> lost = autosave_.NewerThan(path);
  if (Status opened = document_.Open(path); !opened) {
    ShowError(Q(opened.error()));
    return false;
  }
  autosave_.Discard();  // the window's earlier work was saved or knowingly discarded (ConfirmDiscard)
  const bool recovered =
      lost && OfferRecovery(
                  *lost, tr("%1 has changes autosaved on %2 that were never saved (KeySketch did not "
                            "close normally). Recover them?")
                             .arg(QFileInfo(path).fileName(), QLocale().toString(lost->written, QLocale::ShortFormat)));
  // Recovered, the window writes where the lost work was (adopted). Lost work that stays (nobody was asked, or
  // it cannot be read) is never written over: the window autosaves to a file of its own.
  if (!recovered) autosave_.Own(lost && QFile::exists(lost->autosave) ? QString() : path);
  AddRecent(path);
  SetFrame(document_.project().keyframes.empty() ? 0 : document_.project().keyframes.front().frame);
  if (!document_.character_problem().isEmpty()) {
    ShowError(tr("Opened %1, but its character does not load: %2").arg(path, document_.character_problem()));
  } else {
    ShowStatus(tr("Opened %1: %2 keyframes").arg(path).arg(document_.project().keyframes.size()));
  }
  return true;
}

std::int64_t MainWindow::MaxPagePixels() const {
  const int megapixels = QSettings().value("scan/max_megapixels", 0).toInt();
  return megapixels > 0 ? std::int64_t{megapixels} * 1'000'000 : scan::ScanOptions{}.max_pixels;
}

QString MainWindow::DialogFolder() const {
  // The project's folder, as Blender and Pencil2D open theirs; a new project's is the working folder.
  return document_.BaseDir();
}

bool MainWindow::SaveProject(const QString& given) {
  // A name typed without the extension still makes a file that opens again, in the app and the CLI.
  const QString path = given.endsWith(".keysketch", Qt::CaseInsensitive) ? given : given + ".keysketch";
  if (Status saved = document_.Save(path); !saved) {
    ShowError(Q(saved.error()));
    return false;
  }
  autosave_.Discard();  // the work is safe in the project now
  autosave_.Own(path);
  AddRecent(path);
  ShowStatus(tr("Saved %1").arg(path));
  last_error_.clear();
  return true;
}

bool MainWindow::ImportImages(const QStringList& paths) {
  std::vector<io::ProjectKeyframe> added;
  QStringList problems;
  const QDir base(document_.BaseDir());
  int frame = document_.project().keyframes.empty() ? -kFrameStep : document_.project().keyframes.back().frame;
  // Pages are read on another thread (a sheet takes seconds) while the window keeps drawing, with a progress
  // dialog that can cancel between pages and a busy cursor.
  QProgressDialog progress(tr("Reading pages…"), tr("Cancel"), 0, static_cast<int>(paths.size()), this);
  progress.setWindowModality(Qt::WindowModal);
  progress.setMinimumDuration(400);
  QApplication::setOverrideCursor(Qt::WaitCursor);
  for (int i = 0; i < paths.size() && !progress.wasCanceled(); ++i) {
    const QString& path = paths[i];
    progress.setLabelText(
        tr("Reading %1 (page %2 of %3)…").arg(QFileInfo(path).fileName()).arg(i + 1).arg(paths.size()));
    progress.setValue(i);
    scan::ScanOptions options;
    options.max_pixels = MaxPagePixels();
    options.max_pixels_setting = Std(tr("File › Largest page to read"));
    // The project's template first; following the drawings, the others after it (the edit below then moves the
    // project to the template the page's figures fit).
    std::vector<Skeleton> templates = {document_.skeleton()};
    for (const Skeleton& s : document_.templates()) {
      if (document_.project().template_auto && s.name != templates[0].name) templates.push_back(s);
    }
    // The job owns everything it touches: a cancelled page finishes on its own and is dropped.
    QFuture<PageRead> job = QtConcurrent::run(
        [options, templates = std::move(templates), file = Std(path)] { return ReadPage(file, options, templates); });
    QFutureWatcher<PageRead> watcher;
    QEventLoop wait;
    connect(&watcher, &QFutureWatcher<PageRead>::finished, &wait, &QEventLoop::quit);
    connect(&progress, &QProgressDialog::canceled, &wait, &QEventLoop::quit);
    watcher.setFuture(job);
    if (!job.isFinished()) wait.exec(QEventLoop::ExcludeUserInputEvents);
    if (!job.isFinished()) {
      problems << tr("Import cancelled at %1; the pages before it were imported").arg(QFileInfo(path).fileName());
      break;
    }
    PageRead page = job.result();
    for (const std::string& w : page.warnings) problems << Q(w);
    if (!page.figures) {
      problems << Q(page.figures.error());
      continue;
    }
    for (Figure& figure : *page.figures) {
      io::ProjectKeyframe k = KeyframeOf(std::move(figure), frame += kFrameStep);
      k.image = Std(base.relativeFilePath(QFileInfo(path).absoluteFilePath()));
      if (page.info.rectified) {  // the canvas shows the page flattened, as the figure was read from it
        for (const auto& corner : page.info.corners_px) k.image_corners.emplace_back(corner[0], corner[1]);
        k.image_page_size = {page.info.width_px, page.info.height_px};
      }
      added.push_back(std::move(k));
    }
  }
  QApplication::restoreOverrideCursor();
  const bool shown = progress.isVisible();
  progress.setValue(static_cast<int>(paths.size()));
  progress.close();
  if (shown) activateWindow();  // the keys go to the window again, not to the closed dialog
  if (!added.empty()) {
    const int first = static_cast<int>(document_.project().keyframes.size());
    const bool ok = document_.Edit(tr("Import %1 keyframes").arg(added.size()), [&](io::Project& p) {
      if (p.keyframes.size() + added.size() > static_cast<size_t>(io::kMaxProjectKeyframes)) return false;
      p.keyframes.insert(p.keyframes.end(), added.begin(), added.end());
      return true;
    });
    if (!ok) {
      problems << tr("A project holds at most %1 keyframes").arg(io::kMaxProjectKeyframes);
    } else {
      document_.SetCurrent(first);
      canvas_->FitFigure();  // a figure on a sheet of several, or on a big page, fills the view
    }
  }
  if (!problems.isEmpty()) {
    ShowError(problems.join("\n"));
    return false;
  }
  ShowStatus(tr("Imported %1 keyframes").arg(added.size()));
  return true;
}

bool MainWindow::ImportFigures(const QStringList& paths) {
  std::vector<io::ProjectKeyframe> added;
  int frame = document_.project().keyframes.empty() ? -kFrameStep : document_.project().keyframes.back().frame;
  for (const QString& path : paths) {
    Result<Figure> figure = io::ReadFigure(Std(path));
    if (!figure) {
      ShowError(Q(figure.error()));
      return false;  // nothing added: a half-done import would be a surprise
    }
    added.push_back(KeyframeOf(std::move(*figure), frame += kFrameStep));
  }
  const int first = static_cast<int>(document_.project().keyframes.size());
  document_.Edit(tr("Import figures"), [&](io::Project& p) {
    p.keyframes.insert(p.keyframes.end(), added.begin(), added.end());
    return !added.empty();
  });
  document_.SetCurrent(first);
  return true;
}

bool MainWindow::ChooseCharacter(const QString& path, const QString& map_path) {
  QGuiApplication::setOverrideCursor(Qt::WaitCursor);  // a character of many megabytes takes a moment to read
  const Status chosen = document_.SetCharacter(path, map_path);
  QGuiApplication::restoreOverrideCursor();
  if (!chosen) {
    ShowError(Q(chosen.error()));
    return false;
  }
  const retarget::CharacterPoser* character = document_.character();
  ShowStatus(character ? tr("Showing and exporting on %1 (its bones mapped by %2)")
                             .arg(QFileInfo(path).fileName(), Q(character->map().name))
                       : tr("Showing and exporting on the template's skeleton"));
  return true;
}

bool MainWindow::ExportAnimation(const QString& path, const ExportOptions& asked) {
  const ShotResult& e = document_.evaluation();
  std::vector<std::vector<Eigen::Vector3d>> joints;
  io::AnimationOptions options;
  options.fps = asked.fps > 0 ? asked.fps : document_.project().fps;
  QStringList left_out;
  for (size_t k = 0; k < e.keyframes.size(); ++k) {
    if (!e.keyframes[k].posed) {
      left_out << QString::number(k + 1);
      continue;
    }
    joints.push_back(e.keyframes[k].optimized);
    options.key_frames.push_back(document_.project().keyframes[k].frame);
  }
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (suffix != "bvh" && suffix != "glb" && suffix != "gltf") {
    ShowError(tr("%1: not an animation file name (.bvh, .glb or .gltf)").arg(path));
    return false;
  }
  if (joints.empty()) {
    ShowError(tr("%1: no keyframe has a pose yet; nothing to export").arg(path));
    return false;
  }
  const int first = asked.first_frame.value_or(options.key_frames.front());
  const int last = asked.last_frame.value_or(options.key_frames.back());
  if (first > last || first < options.key_frames.front() || last > options.key_frames.back()) {
    ShowError(tr("%1: frames %2–%3 are not within the animation, frames %4–%5")
                  .arg(path)
                  .arg(first)
                  .arg(last)
                  .arg(options.key_frames.front())
                  .arg(options.key_frames.back()));
    return false;
  }
  Result<io::Animation> animation = io::MakeAnimation(document_.skeleton(), joints, options);
  if (!animation) {
    ShowError(path + ": " + Q(animation.error()));
    return false;
  }
  // A range inside the keys: cut after the whole animation is made, so its frames are the whole one's.
  if (first != options.key_frames.front() || last != options.key_frames.back()) {
    *animation = CutAnimation(*animation, first, last);
  }
  std::string bytes;
  if (!document_.project().character.empty()) {
    // The project's character, or a refusal: an export on the template's skeleton would not be what was asked for.
    const retarget::CharacterPoser* character = document_.character();
    if (!character) {
      ShowError(tr("%1: not exported: %2").arg(path, document_.character_problem()));
      return false;
    }
    Result<std::string> file =
        retarget::RetargetedFile(character->character(), character->map(), *animation, Std(path));
    if (!file) {
      ShowError(Q(file.error()));
      return false;
    }
    bytes = std::move(*file);
  } else if (suffix == "bvh") {
    bytes = io::AnimationToBvh(*animation);
  } else {
    Result<std::string> gltf =
        io::AnimationToGltf(*animation, suffix == "glb" ? io::GltfContainer::kBinary : io::GltfContainer::kText);
    if (!gltf) {
      ShowError(path + ": " + Q(gltf.error()));
      return false;
    }
    bytes = std::move(*gltf);
  }
  if (Status written = io::WriteFileAtomically(Std(path), bytes); !written) {
    ShowError(Q(written.error()));
    return false;
  }
  const QString exported = tr("Exported frames %1–%2 at %3 fps to %4").arg(first).arg(last).arg(options.fps).arg(path);
  ShowStatus(left_out.isEmpty()
                 ? exported
                 : tr("%1; keyframes %2 have no pose yet and were left out").arg(exported, left_out.join(", ")));
  return true;
}

void MainWindow::CopyFigure() {
  const int k = document_.current();
  if (k < 0) return;
  QApplication::clipboard()->setText(Q(io::FigureToJson(document_.project().keyframes[k].figure)));
  ShowStatus(tr("Copied the figure as figure-file JSON"));
}

void MainWindow::PasteFigure() {
  Result<Figure> figure = io::ParseFigure(Std(QApplication::clipboard()->text()), "the clipboard");
  if (!figure) return ShowError(Q(figure.error()));
  const int at = static_cast<int>(document_.project().keyframes.size());
  document_.Edit(tr("Paste figure"), [&](io::Project& p) {
    p.keyframes.push_back(KeyframeOf(*figure, p.keyframes.empty() ? 0 : p.keyframes.back().frame + kFrameStep));
    return true;
  });
  document_.SetCurrent(at);
}

void MainWindow::ShowError(const QString& message) {
  last_error_ = message;
  const QStringList lines = message.split('\n', Qt::SkipEmptyParts);
  const QString first = lines.isEmpty() ? message : lines.front();
  statusBar()->showMessage(lines.size() > 1 ? tr("%1 (and %2 more)").arg(first).arg(lines.size() - 1) : first, 15000);
  if (QGuiApplication::platformName() == "offscreen") return;  // batch and tests: no one to click OK
  // Every word of a long report is kept: the dialog says the first problem and holds the rest under Details.
  auto* box = new QMessageBox(QMessageBox::Warning, tr("KeySketch"), message, QMessageBox::Ok, this);
  if (lines.size() > 3 || message.size() > 400) {
    box->setText(tr("%1\n\n%2 problems in all: see Details.").arg(first).arg(lines.size()));
    box->setDetailedText(message);
  }
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

void MainWindow::ShowStatus(const QString& message) { statusBar()->showMessage(message, 8000); }

QString MainWindow::AutosaveFolder() {
  return QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation)).filePath("autosave");
}

void MainWindow::WriteAutosave() {
  if (!document_.modified() || batch_) return;
  const std::string bytes = io::ProjectToJson(document_.project(), document_.skeleton());
  QString error;
  if (!autosave_.Write(QByteArray::fromStdString(bytes), document_.path(), &error)) ShowStatus(error);
}

bool MainWindow::OfferRecovery(const Autosave::Orphan& orphan, const QString& question) {
  const Recovery answer = prompt_(question);
  if (answer == Recovery::kNotAsked) return false;  // kept for when someone can answer
  if (answer == Recovery::kDiscard) {
    Autosave::Remove(orphan.autosave);
    return false;
  }
  Result<io::Project> project = io::ReadProject(Std(orphan.autosave), Std(document_.template_dir()));
  if (!project) {
    ShowError(tr("The autosaved work cannot be read: %1").arg(Q(project.error())));
    return false;
  }
  if (Status reset = document_.Reset(std::move(*project), orphan.project_path); !reset) {
    ShowError(Q(reset.error()));
    return false;
  }
  autosave_.Adopt(orphan.autosave);
  document_.undo_stack()->resetClean();  // recovered work is unsaved work
  RefreshTitle();
  SetFrame(document_.project().keyframes.empty() ? 0 : document_.project().keyframes.front().frame);
  ShowStatus(tr("Recovered the work autosaved on %1").arg(QLocale().toString(orphan.written, QLocale::ShortFormat)));
  return true;
}

bool MainWindow::RecoverAutosave() {
  const std::vector<Autosave::Orphan> orphans = autosave_.Orphans();
  if (orphans.empty()) return false;
  const Autosave::Orphan& newest = orphans.front();
  const QString name =
      newest.project_path.isEmpty() ? tr("an unsaved project") : QFileInfo(newest.project_path).fileName();
  return OfferRecovery(newest, tr("KeySketch did not close normally. Recover the work on %1 autosaved on %2?")
                                   .arg(name, QLocale().toString(newest.written, QLocale::ShortFormat)));
}

void MainWindow::SetBatch(bool batch) {
  batch_ = batch;
  if (!batch) return;
  autosave_timer_.stop();
  prompt_ = [](const QString&) { return Recovery::kNotAsked; };
}

void MainWindow::AddRecent(const QString& path) {
  if (batch_) return;
  QSettings settings;
  QStringList recent = settings.value("recent").toStringList();
  recent.removeAll(QFileInfo(path).absoluteFilePath());
  recent.prepend(QFileInfo(path).absoluteFilePath());
  while (recent.size() > kMaxRecent) recent.removeLast();
  settings.setValue("recent", recent);
  RebuildRecentMenu();
}

void MainWindow::RebuildRecentMenu() {
  recent_menu_->clear();
  const QStringList recent = QSettings().value("recent").toStringList();
  for (const QString& path : recent) {
    recent_menu_->addAction(QFileInfo(path).fileName() + "  (" + QFileInfo(path).absolutePath() + ")", this,
                            [this, path] {
                              if (ConfirmDiscard()) OpenProject(path);
                            });
  }
  recent_menu_->setEnabled(!recent.isEmpty());
}

bool MainWindow::ConfirmDiscard() {
  if (!document_.modified() || QGuiApplication::platformName() == "offscreen") return true;
  const auto answer = QMessageBox::question(this, tr("KeySketch"), tr("Save the changes to this project first?"),
                                            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Save) {
    QString path = document_.path();
    if (path.isEmpty())
      path = QFileDialog::getSaveFileName(this, tr("Save project"), DialogFolder(),
                                          tr("KeySketch projects (*.keysketch)"));
    return !path.isEmpty() && SaveProject(path);
  }
  return true;
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!ConfirmDiscard()) return event->ignore();
  autosave_.Discard();  // saved or knowingly discarded: a clean exit leaves nothing to recover
  SaveLayout();
  event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  // A project opens; images and figure files become keyframes in the order they were dropped.
  for (const QUrl& url : event->mimeData()->urls()) {
    const QString path = url.toLocalFile();
    if (path.endsWith(".keysketch", Qt::CaseInsensitive)) {
      if (ConfirmDiscard()) OpenProject(path);
      return event->acceptProposedAction();
    }
  }
  for (const QUrl& url : event->mimeData()->urls()) {
    const QString path = url.toLocalFile();
    if (scan::IsImagePath(Std(path))) {
      ImportImages({path});
    } else if (path.endsWith(".json", Qt::CaseInsensitive)) {
      ImportFigures({path});
    } else {
      ShowError(tr("%1: not a project, page image or figure file").arg(path));
    }
  }
  event->acceptProposedAction();
}

}  // namespace keysketch::app
