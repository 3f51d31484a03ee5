// MainWindow: the document wired to the views — refreshing them, frames and playback, errors, and the window's own
// events. Layout, actions, files and keyframe edits are in main_window_{layout,actions,files,keyframes}.cc.
#include "main_window.h"

#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QDragEnterEvent>
#include <QFileInfo>
#include <QLabel>
#include <QMessageBox>
#include <QMimeData>
#include <QSpinBox>
#include <QStatusBar>
#include <QToolButton>

#include "keysketch/animate/inbetween.h"
#include "keysketch/io/project_file.h"
#include "keysketch/retarget/character.h"
#include "keysketch/scan/scan.h"
#include "main_window_helpers.h"

namespace keysketch::app {

io::ProjectKeyframe KeyframeOf(Figure figure, int frame) {
  io::ProjectKeyframe k;
  k.frame = frame;
  for (size_t b = 0; b < figure.bones.size(); ++b) k.bone_strokes.push_back(static_cast<int>(b));
  k.figure = std::move(figure);
  return k;
}

namespace {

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
  // Back from a terminal where `keysketch template from-drawing` made a template: its drawings may fit it now.
  connect(qApp, &QGuiApplication::applicationStateChanged, this, [this](Qt::ApplicationState state) {
    if (state == Qt::ApplicationActive) document_.ReloadTemplatesIfChanged();
  });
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
                                                                       : kMaxAnimationFrames - 1);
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
    if (strip_icons_[k] != drawn) {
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
    joints = animate::JointPositions(e.animation->skeleton, animate::SampleAnimation(*e.animation, frame_));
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

void MainWindow::SetBatch(bool batch) {
  batch_ = batch;
  if (!batch) return;
  autosave_timer_.stop();
  prompt_ = [](const QString&) { return Recovery::kNotAsked; };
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
