// The monkey: thousands of random actions on the real window, as a restless user would make them — strokes, joint
// moves, erasing, right-clicks, suggestion clicks, keyframes made, deleted, reordered, copied and pasted, runs of
// undo and redo, squashiness drags, play and scrub, save, reopen, export, keyframe diamonds dragged on the timeline,
// drags on its ruler, thumbnails dragged along the strip, onion-skin options. After every action the document must be
// valid and the views must agree with it; after every save, reading the file gives the same document; at the end,
// undoing everything gives the document as it was last opened. Any crash, sanitizer report or broken invariant
// fails the run, which prints the seed and the actions to replay it.
//
//   KEYSKETCH_MONKEY_SEED=N     the run to make (default 1)
//   KEYSKETCH_MONKEY_ACTIONS=N  how many actions (default 4000: the test suite's budget; run more by hand)
#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QDir>
#include <QDragEnterEvent>
#include <QMimeData>
#include <QSlider>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "keysketch/io/figure_file.h"
#include "keysketch/io/project_file.h"
#include "main_window.h"
#include "synthetic.h"

using namespace keysketch;
using namespace keysketch::app;

namespace {

long EnvNumber(const char* name, long fallback) {
  const char* value = std::getenv(name);
  return value && *value ? std::strtol(value, nullptr, 10) : fallback;
}

class Monkey {
 public:
  Monkey(MainWindow* window, unsigned seed, const QString& folder)
      : w_(window), d_(window->document()), random_(seed), seed_(seed), folder_(folder) {
    human_ = testing::LoadBundled("human");
    base_ = TextWithoutView();
  }

  // Runs `count` actions; false, having said why, at the first broken invariant.
  bool Run(long count) {
    for (long i = 0; i < count; ++i) {
      const std::string action = Act();
      log_.push_back(action);
      if (std::string why = Check(); !why.empty()) return Fail(i, why);
      if (i % 25 == 0) w_->grab();  // every view paints what is there now
    }
    // Undoing everything gives the document as it was last opened (or new).
    while (d_->undo_stack()->canUndo()) d_->undo_stack()->undo();
    if (TextWithoutView() != base_) {
      return Fail(count, "undoing every step does not give back the document last opened");
    }
    return true;
  }

 private:
  std::string Text() const { return io::ProjectToJson(d_->project(), d_->skeleton()); }
  // Without the orbit view's angle, which is saved but not undone (a view setting).
  std::string TextWithoutView() const {
    io::Project p = d_->project();
    p.orbit_yaw_deg = p.orbit_pitch_deg = 0;
    return io::ProjectToJson(p, d_->skeleton());
  }
  int Pick(int n) { return n <= 0 ? 0 : static_cast<int>(random_() % static_cast<unsigned>(n)); }
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(random_); }
  int KeyframeCount() const { return static_cast<int>(d_->project().keyframes.size()); }
  const io::ProjectKeyframe* Current() const {
    return d_->current() < 0 ? nullptr : &d_->project().keyframes[d_->current()];
  }

  bool Fail(long at, const std::string& why) {
    std::fprintf(stderr,
                 "monkey: seed %u, action %ld: %s\nmonkey: replay with KEYSKETCH_MONKEY_SEED=%u "
                 "KEYSKETCH_MONKEY_ACTIONS=%ld; the actions were:\n",
                 seed_, at + 1, why.c_str(), seed_, at + 1);
    const size_t from = log_.size() > 60 ? log_.size() - 60 : 0;
    for (size_t i = from; i < log_.size(); ++i) std::fprintf(stderr, "  %zu %s\n", i + 1, log_[i].c_str());
    return false;
  }

  // What must hold after any action.
  std::string Check() {
    if (!problem_.empty()) return problem_;
    const io::Project& p = d_->project();
    const ShotResult& e = d_->evaluation();
    if (Status valid = io::ValidateProject(p, d_->skeleton(), "the document"); !valid) return valid.error();
    if (e.keyframes.size() != p.keyframes.size()) return "the evaluation has another number of keyframes";
    const int k = d_->current();
    if (p.keyframes.empty() ? k != -1 : (k < 0 || k >= KeyframeCount())) return "the current keyframe is out of range";
    for (const KeyframeResult& r : e.keyframes) {
      if (!r.posed) continue;
      if (static_cast<int>(r.optimized.size()) != d_->skeleton().joint_count())
        return "a posed keyframe without joints";
      for (const Eigen::Vector3d& q : r.optimized) {
        if (!q.allFinite()) return "a posed keyframe with a joint that is not finite";
      }
    }
    // The timeline and the strip show the document as it is.
    if (w_->timeline()->last_frame() != (p.keyframes.empty() ? 0 : p.keyframes.back().frame)) {
      return "the timeline's range is not the keyframes'";
    }
    if (w_->timeline()->frame() != w_->frame()) return "the timeline's playhead is not the window's frame";
    if (w_->keyframe_strip()->count() != KeyframeCount()) return "the strip has another number of thumbnails";
    if (w_->keyframe_strip()->currentRow() != k) return "the strip's current thumbnail is not the current keyframe";
    const CanvasWidget::OnionSkin& onion = w_->canvas()->onion_skin();
    if (onion.count < 1 || onion.count > 3 || !(onion.opacity > 0 && onion.opacity <= 1)) {
      return "onion skin options out of range";
    }
    const size_t shown = w_->front_view()->joints().size();
    if (shown != 0 && static_cast<int>(shown) != d_->skeleton().joint_count())
      return "the drawn view shows a part pose";
    if (e.animation && shown == 0)
      return "frame " + std::to_string(w_->frame()) + " shows no pose, though keyframes are posed";
    if (d_->character() && shown != 0 && !w_->orbit_view()->character())
      return "the orbit view shows a pose but not the character";
    return "";
  }

  QPoint OnCanvas(const Eigen::Vector2d& page) const { return w_->canvas()->ToWidget(page).toPoint(); }

  void Drag(const std::vector<QPoint>& at, Qt::MouseButton button = Qt::LeftButton) {
    CanvasWidget* canvas = w_->canvas();
    QTest::mousePress(canvas, button, Qt::NoModifier, at.front());
    for (size_t i = 1; i < at.size(); ++i) {
      for (int s = 1; s <= 3; ++s) {
        const QPoint p = at[i - 1] + (at[i] - at[i - 1]) * s / 3;
        QMouseEvent move(QEvent::MouseMove, p, canvas->mapToGlobal(p), Qt::NoButton, button, Qt::NoModifier);
        QApplication::sendEvent(canvas, &move);
      }
    }
    QTest::mouseRelease(canvas, button, Qt::NoModifier, at.back());
  }

  Eigen::Vector2d RandomPagePoint() { return {Uniform(100, 900), Uniform(100, 900)}; }

  Eigen::Vector2d RandomJoint() {
    const io::ProjectKeyframe* k = Current();
    if (!k || k->figure.joints_px.empty()) return RandomPagePoint();
    return k->figure.joints_px[Pick(static_cast<int>(k->figure.joints_px.size()))];
  }

  void Key(Qt::Key key, Qt::KeyboardModifiers modifiers = Qt::NoModifier) { QTest::keyClick(w_, key, modifiers); }

  // A left-button drag on a widget other than the canvas (the timeline).
  void DragOn(QWidget* widget, QPoint from, QPoint to) {
    QTest::mousePress(widget, Qt::LeftButton, Qt::NoModifier, from);
    for (int s = 1; s <= 3; ++s) {
      const QPoint p = from + (to - from) * s / 3;
      QMouseEvent move(QEvent::MouseMove, p, widget->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(widget, &move);
    }
    QTest::mouseRelease(widget, Qt::LeftButton, Qt::NoModifier, to);
  }

  // One random action, named for the log.
  std::string Act() {
    w_->canvas()->repaint();  // the canvas's page transform as the user would see it
    // Past 8 keyframes deleting wins over adding, so the project stays the size an animator works at.
    const bool crowded = KeyframeCount() > 8;
    switch (Pick(crowded ? 35 : 25)) {
      case 0:
      case 1: {  // a stroke of 2–4 points, often from a joint
        w_->canvas()->SetTool(CanvasWidget::Tool::kDraw);
        std::vector<QPoint> at = {OnCanvas(Pick(2) ? RandomJoint() : RandomPagePoint())};
        for (int n = 1 + Pick(3); n > 0; --n) at.push_back(OnCanvas(RandomPagePoint()));
        Drag(at);
        return "stroke of " + std::to_string(at.size()) + " points";
      }
      case 2:
      case 3: {  // a whole figure pasted, drawn from a random standing pose
        const Figure figure = testing::Draw(human_, testing::RandomStandingHuman(human_, &random_, 0.4), 350,
                                            {500 + Uniform(-50, 50), 450 + Uniform(-50, 50)});
        QApplication::clipboard()->setText(QString::fromStdString(io::FigureToJson(figure)));
        Key(Qt::Key_V, Qt::ControlModifier);
        return "paste a drawn figure";
      }
      case 4: {
        w_->canvas()->SetTool(CanvasWidget::Tool::kMove);
        const QPoint from = OnCanvas(RandomJoint());
        Drag({from, from + QPoint(Pick(61) - 30, Pick(61) - 30)});
        w_->canvas()->SetTool(CanvasWidget::Tool::kDraw);
        return "move a joint";
      }
      case 5: {
        w_->canvas()->SetTool(CanvasWidget::Tool::kErase);
        const io::ProjectKeyframe* k = Current();
        if (k && !k->figure.bones.empty()) {
          const auto [a, b] = k->figure.bones[Pick(static_cast<int>(k->figure.bones.size()))];
          QTest::mouseClick(w_->canvas(), Qt::LeftButton, Qt::NoModifier,
                            OnCanvas((k->figure.joints_px[a] + k->figure.joints_px[b]) / 2));
        }
        w_->canvas()->SetTool(CanvasWidget::Tool::kDraw);
        return "erase a stroke";
      }
      case 6:
        QTest::mouseClick(w_->canvas(), Qt::RightButton, Qt::NoModifier, OnCanvas(RandomJoint()));
        return "right-click a joint";
      case 7:
      case 8: {
        SuggestionStrip* strip = w_->suggestions();
        if (strip->count() == 0) return "no suggestion to click";
        const int i = Pick(strip->count());
        QTest::mouseClick(strip, Qt::LeftButton, Qt::NoModifier, strip->ThumbnailRect(i).center());
        return "click suggestion " + std::to_string(i);
      }
      case 9: Key(Qt::Key_K, Qt::ControlModifier); return "new keyframe";
      case 10: Key(Qt::Key_Delete, Qt::ControlModifier | Qt::ShiftModifier); return "delete keyframe";
      case 11: Key(Pick(2) ? Qt::Key_BracketLeft : Qt::Key_BracketRight, Qt::ControlModifier); return "move keyframe";
      case 12:
        Key(Qt::Key_C, Qt::ControlModifier);
        Key(Qt::Key_V, Qt::ControlModifier);
        return "copy and paste";
      case 13: {
        const int n = 1 + Pick(6);
        for (int i = 0; i < n; ++i) Key(Qt::Key_Z, Qt::ControlModifier);
        return "undo " + std::to_string(n);
      }
      case 14: {
        const int n = 1 + Pick(4);
        for (int i = 0; i < n; ++i) Key(Qt::Key_Y, Qt::ControlModifier);
        return "redo " + std::to_string(n);
      }
      case 15: {  // a drag of the squashiness slider: several values in a row, merged into one step
        QSlider* slider = w_->squash_slider();
        for (int i = 0; i < 3; ++i) slider->setValue(Pick(101));
        return "squashiness drag";
      }
      case 16: {  // scrub, step, play a few frames
        switch (Pick(4)) {
          case 0: w_->SetFrame(Pick(120) - 10); return "scrub";
          case 1: Key(Pick(2) ? Qt::Key_Period : Qt::Key_Comma); return "step a frame";
          case 2: Key(Pick(2) ? Qt::Key_Period : Qt::Key_Comma, Qt::AltModifier); return "step a keyframe";
          default:
            w_->SetPlaying(true);
            QTest::qWait(60);
            w_->SetPlaying(false);
            return "play";
        }
      }
      case 17: {
        const QString path = QDir(folder_).filePath(QString("monkey-%1.keysketch").arg(Pick(3)));
        if (!w_->SaveProject(path)) return "save refused: " + w_->lastError().toStdString();
        Result<io::Project> read = io::ReadProject(path.toStdString(), d_->template_dir().toStdString());
        // On disk the character's path is relative to the project's folder; in the document, absolute.
        if (read && !read->character.empty())
          read->character =
              QDir::cleanPath(QDir(folder_).absoluteFilePath(QString::fromStdString(read->character))).toStdString();
        if (!read || io::ProjectToJson(*read, d_->skeleton()) != Text())
          problem_ = "the saved project reads back otherwise";
        if (Pick(4) == 0) {  // and open it again
          if (!w_->OpenProject(path)) return "reopen refused: " + w_->lastError().toStdString();
          base_ = TextWithoutView();
          return "save and reopen";
        }
        return "save";
      }
      case 18: {
        if (Pick(3) == 0) {  // File › Character… or File › No character
          const bool on = Pick(2);
          w_->ChooseCharacter(on ? QStringLiteral(KEYSKETCH_SOURCE_DIR "/fuzz/corpus/character/mixamo.glb")
                                 : QString());
          return on ? "character" : "no character";
        }
        const QString path = QDir(folder_).filePath(Pick(2) ? "monkey.bvh" : "monkey.glb");
        w_->ExportAnimation(path);
        return "export";
      }
      case 19:
        if (KeyframeCount() > 0) d_->SetCurrent(Pick(KeyframeCount()));
        return "select a keyframe";
      case 20: {  // a keyframe's diamond dragged along the timeline
        TimelineWidget* t = w_->timeline();
        if (KeyframeCount() == 0) return "no keyframe to retime";
        const int k = Pick(KeyframeCount());
        const QPoint from = t->MarkerCentre(k);
        DragOn(t, from, QPoint(Pick(t->width()), from.y() + Pick(9) - 4));
        return "drag keyframe " + std::to_string(k) + "'s diamond";
      }
      case 21: {  // a press and drag on the ruler: scrubbing
        TimelineWidget* t = w_->timeline();
        DragOn(t, QPoint(Pick(t->width()), 2 + Pick(16)), QPoint(Pick(t->width()), 2 + Pick(16)));
        if (t->frame() != w_->frame()) problem_ = "the timeline's playhead is not the window's frame";
        return "scrub on the ruler";
      }
      case 22: {  // a thumbnail dragged along the strip: the drag's events, as offscreen QDrag has no drag loop
        KeyframeStrip* strip = w_->keyframe_strip();
        if (strip->count() == 0) return "no thumbnail to drag";
        const int from = Pick(strip->count());
        const QRect target = strip->visualItemRect(strip->item(Pick(strip->count())));
        const QPoint at(target.left() + Pick(target.width() + 1), target.center().y());
        std::unique_ptr<QMimeData> carried(strip->DragData(from));
        QDragEnterEvent enter(at, Qt::MoveAction, carried.get(), Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(strip->viewport(), &enter);
        QDragMoveEvent over(at, Qt::MoveAction, carried.get(), Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(strip->viewport(), &over);
        QDropEvent drop(at, Qt::MoveAction, carried.get(), Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(strip->viewport(), &drop);
        return "drag thumbnail " + std::to_string(from) + " in the strip";
      }
      case 23: {  // an onion-skin option, or the onion skin on or off
        static const char* const kOptions[] = {"onion-previous",   "onion-next",      "onion-count-1",
                                               "onion-count-2",    "onion-count-3",   "onion-opacity-25",
                                               "onion-opacity-50", "onion-opacity-75"};
        if (Pick(4) == 0) {
          Key(Qt::Key_O);
          return "onion skin on or off";
        }
        const char* name = kOptions[Pick(8)];
        QAction* action = w_->findChild<QAction*>(name);
        if (!action) {
          problem_ = std::string("no action ") + name;
          return "onion option";
        }
        action->trigger();
        return std::string("onion option ") + name;
      }
      case 24: {  // the orbit view turned
        QWidget* orbit = w_->orbit_view();
        const QPoint from(Pick(orbit->width()), Pick(orbit->height()));
        DragOn(orbit, from, from + QPoint(Pick(400) - 200, Pick(400) - 200));
        return "turn the orbit view";
      }
      default:  // a crowded project thins out
        Key(Qt::Key_Delete, Qt::ControlModifier | Qt::ShiftModifier);
        return "delete keyframe (crowded)";
    }
  }

  MainWindow* w_;
  Document* d_;
  std::mt19937 random_;
  unsigned seed_;
  QString folder_;
  Skeleton human_;
  std::string base_;
  std::vector<std::string> log_;
  std::string problem_;  // found during an action, reported by Check
};

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QStandardPaths::setTestModeEnabled(true);
  QCoreApplication::setOrganizationName("KeySketchTest");
  QCoreApplication::setApplicationName("KeySketchMonkey");
  const unsigned seed = static_cast<unsigned>(EnvNumber("KEYSKETCH_MONKEY_SEED", 1));
  const long actions = EnvNumber("KEYSKETCH_MONKEY_ACTIONS", 4000);
  std::printf("monkey: seed %u, %ld actions\n", seed, actions);
  QTemporaryDir folder;
  MainWindow window(KEYSKETCH_TEMPLATE_DIR);
  window.SetBatch(true);  // no autosave timer, no settings written
  window.resize(1280, 800);
  window.show();
  if (!QTest::qWaitForWindowExposed(&window)) return 1;
  if (!window.OpenProject(KEYSKETCH_SOURCE_DIR "/examples/jumping-jacks.keysketch")) return 1;
  Monkey monkey(&window, seed, folder.path());
  const bool ok = monkey.Run(actions);
  std::printf("monkey: %s, %ld actions, %zu keyframes at the end\n", ok ? "passed" : "FAILED", actions,
              window.document()->project().keyframes.size());
  return ok ? 0 : 1;
}
