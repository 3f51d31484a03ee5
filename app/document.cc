#include "document.h"

#include <QDir>
#include <QFileInfo>
#include <QUndoCommand>

#include "keysketch/io/atomic_file.h"

namespace keysketch::app {
namespace {

// One edit as the project before and after it: projects are small (a few kilobytes a keyframe), so snapshots keep
// undo exact and simple.
class SnapshotCommand : public QUndoCommand {
 public:
  SnapshotCommand(Document* document, io::Project before, io::Project after, const QString& text, int merge_id)
      : QUndoCommand(text), document_(document), before_(std::move(before)), after_(std::move(after)),
        merge_id_(merge_id) {}
  void undo() override { document_->Apply(before_); }
  void redo() override { document_->Apply(after_); }
  int id() const override { return merge_id_; }
  bool mergeWith(const QUndoCommand* other) override {
    if (other->id() != id()) return false;
    after_ = static_cast<const SnapshotCommand*>(other)->after_;
    return true;
  }

 private:
  Document* document_;
  io::Project before_, after_;
  int merge_id_;
};

// What an edit changed, for re-evaluating no more than it needs.
struct Change {
  bool drawings = true;  // anything the labelings and reconstructions read: redo everything
  int first_pins = -1;   // else: the first keyframe whose pins changed, or -1 when only the squashiness did
};

Change Compare(const io::Project& a, const io::Project& b) {
  Change change;
  if (a.keyframes.size() != b.keyframes.size() || a.template_name != b.template_name || a.fps != b.fps ||
      a.optimize != b.optimize || a.longest_lengths != b.longest_lengths) {
    return change;
  }
  for (size_t k = 0; k < a.keyframes.size(); ++k) {
    const io::ProjectKeyframe &x = a.keyframes[k], &y = b.keyframes[k];
    if (x.frame != y.frame || x.figure.joints_px != y.figure.joints_px || x.figure.bones != y.figure.bones ||
        x.labeling != y.labeling) {
      return change;
    }
    if (x.pins != y.pins && change.first_pins < 0) change.first_pins = static_cast<int>(k);
  }
  change.drawings = false;
  return change;
}

}  // namespace

Document::Document(QString template_dir, QObject* parent) : QObject(parent), template_dir_(std::move(template_dir)) {
  Status ok = Reset(io::Project{}, QString());
  Q_ASSERT(ok.ok());
}

Status Document::Reset(io::Project project, QString path) {
  if (!evaluator_ || evaluator_->skeleton().name != project.template_name) {
    auto evaluator = ProjectEvaluator::Create(project.template_name, template_dir_.toStdString());
    if (!evaluator) return Error{evaluator.error()};
    evaluator_ = std::move(*evaluator);
  }
  if (Status valid = io::ValidateProject(project, evaluator_->skeleton(), path.toStdString()); !valid) return valid;
  project_ = std::move(project);
  evaluation_ = evaluator_->Evaluate(project_);
  undo_.clear();
  path_ = std::move(path);
  current_ = project_.keyframes.empty() ? -1 : 0;
  emit pathChanged(path_);
  emit changed();
  emit currentChanged(current_);
  return Status::Ok();
}

Status Document::Open(const QString& path) {
  Result<io::Project> project = io::ReadProject(path.toStdString(), template_dir_.toStdString());
  if (!project) return Error{project.error()};
  return Reset(std::move(*project), path);
}

Status Document::WriteCopy(const QString& path) const {
  return io::WriteFileAtomically(path.toStdString(), io::ProjectToJson(project_, skeleton()));
}

Status Document::Save(const QString& path) {
  if (Status written = WriteCopy(path); !written) return written;
  undo_.setClean();
  if (path != path_) {
    path_ = path;
    emit pathChanged(path_);
  }
  return Status::Ok();
}

void Document::SetCurrent(int keyframe) {
  keyframe = project_.keyframes.empty() ? -1 : std::clamp(keyframe, 0, static_cast<int>(project_.keyframes.size()) - 1);
  if (keyframe == current_) return;
  current_ = keyframe;
  emit currentChanged(current_);
}

bool Document::Edit(const QString& text, const std::function<bool(io::Project&)>& change, int merge_id) {
  io::Project next = project_;
  if (!change(next)) return false;
  if (!io::ValidateProject(next, skeleton(), "edit").ok()) return false;
  undo_.push(new SnapshotCommand(this, project_, std::move(next), text, merge_id));  // redo() applies it
  return true;
}

void Document::Apply(const io::Project& project) {
  const Change change = Compare(project_, project);
  project_ = project;
  if (change.drawings || evaluation_.keyframes.size() != project_.keyframes.size()) {
    evaluation_ = evaluator_->Evaluate(project_);
  } else if (change.first_pins >= 0) {
    evaluator_->Rerank(project_, change.first_pins, &evaluation_);
  } else {
    evaluator_->Resolve(project_, &evaluation_);
  }
  // The current keyframe is brought into range before anyone hears of the change: a view refreshed with the last
  // keyframe deleted would index past the end.
  const int clamped = project_.keyframes.empty() ? -1 : std::clamp(current_, 0, static_cast<int>(project_.keyframes.size()) - 1);
  const bool moved = clamped != current_;
  current_ = clamped;
  emit changed();
  if (moved) emit currentChanged(current_);
}

QString Document::BaseDir() const {
  return path_.isEmpty() ? QDir::currentPath() : QFileInfo(path_).absolutePath();
}

}  // namespace keysketch::app
