// MainWindow's keyframe edits: new, delete, move, turn around, adopt a suggested flip, copy and paste a figure.
// Each is one undoable edit of the document.
#include <QApplication>
#include <QClipboard>

#include "keysketch/io/figure_file.h"
#include "keysketch/io/project_file.h"
#include "keysketch/label/labeling.h"
#include "main_window.h"
#include "main_window_helpers.h"

namespace keysketch::app {

QString MainWindow::KeyframeLimit() { return tr("A project holds at most %1 keyframes").arg(io::kMaxProjectKeyframes); }

void MainWindow::NewKeyframe() {
  const int count = static_cast<int>(document_.project().keyframes.size());
  if (count >= io::kMaxProjectKeyframes) return ShowError(KeyframeLimit());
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
  if (at >= io::kMaxProjectKeyframes) return ShowError(KeyframeLimit());
  document_.Edit(tr("Paste figure"), [&](io::Project& p) {
    p.keyframes.push_back(KeyframeOf(*figure, p.keyframes.empty() ? 0 : p.keyframes.back().frame + kFrameStep));
    return true;
  });
  document_.SetCurrent(at);
}

}  // namespace keysketch::app
