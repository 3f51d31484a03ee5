#include "document.h"

#include <QDateTime>
#include <QDir>
#include <QFileInfo>
#include <QUndoCommand>
#include <algorithm>

#include "keysketch/io/atomic_file.h"
#include "keysketch/io/data_folder.h"
#include "keysketch/io/file_name.h"
#include "keysketch/io/template_file.h"
#include "keysketch/shot/shot_export.h"
#include "keysketch/shot/template_for_drawings.h"

namespace keysketch::app {
namespace {

// One edit as the project before and after it: projects are small (a few kilobytes a keyframe), so snapshots keep
// undo exact and simple.
class SnapshotCommand : public QUndoCommand {
 public:
  SnapshotCommand(Document* document, io::Project before, io::Project after, const QString& text, int merge_id)
      : QUndoCommand(text),
        document_(document),
        before_(std::move(before)),
        after_(std::move(after)),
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

// The paths a project holds (its template file, character, map and keyframes' page images) are absolute in memory
// and relative to the project file's folder on disk: saved to another folder, the project still finds them.
std::string Absolute(const std::string& path, const QString& folder) {
  return io::InFolder(path, QDir(folder).absolutePath().toStdString());
}

bool SameDrawings(const io::Project& a, const io::Project& b) {
  return std::equal(a.keyframes.begin(), a.keyframes.end(), b.keyframes.begin(), b.keyframes.end(),
                    [](const io::ProjectKeyframe& x, const io::ProjectKeyframe& y) { return x.figure == y.figure; });
}

// What the artist's template folder holds, as a string that changes when a file there is added, removed or
// rewritten: names, sizes and times of change.
QString FolderStamp(const std::string& folder) {
  if (folder.empty()) return QString();
  QString stamp;
  for (const QFileInfo& f : QDir(QString::fromStdString(folder)).entryInfoList(QDir::Files, QDir::Name)) {
    stamp += f.fileName() + '\n' + QString::number(f.size()) + '\n' +
             QString::number(f.lastModified().toMSecsSinceEpoch()) + '\n';
  }
  return stamp;
}

std::string Relative(const std::string& path, const QString& folder) {
  if (path.empty()) return path;
  return QDir(folder).relativeFilePath(QString::fromStdString(path)).toStdString();
}

}  // namespace

Document::Document(QString template_dir, QObject* parent) : QObject(parent), template_dir_(std::move(template_dir)) {
  ReloadTemplates();
  Status ok = Reset(io::Project{}, QString());
  KS_CHECK(ok.ok(), "an empty project did not load");
}

void Document::ReloadTemplates() {
  // A template that does not load is left out of the choice; Reset says so if it is `human`, and the artist's are
  // listed with their reasons by `keysketch template list`.
  own_templates_stamp_ = FolderStamp(io::UserTemplateFolder());
  TemplatesToTry loaded = LoadTemplatesToTry(template_dir_.toStdString());
  for (const std::string& problem : loaded.own_problems) qWarning("%s", problem.c_str());
  templates_ = std::move(loaded.templates);
  bundled_count_ = loaded.bundled_count;
  template_checked_ = false;  // the drawings may fit one of the new templates
  emit templatesChanged();
}

bool Document::ReloadTemplatesIfChanged() {
  if (FolderStamp(io::UserTemplateFolder()) == own_templates_stamp_) return false;
  ReloadTemplates();
  // A project that follows its drawings moves onto a template just made for them, as one step the artist can undo.
  if (project_.template_auto) {
    const std::string was = io::ProjectTemplate(project_, "");
    Edit(tr("Template from the drawing"), [&](io::Project& p) {
      FollowDrawings(&p);
      return io::ProjectTemplate(p, "") != was;
    });
  }
  return true;
}

void Document::FollowDrawings(io::Project* project) const {
  std::vector<const Skeleton*> candidates;
  for (const Skeleton& s : templates_) candidates.push_back(&s);
  // A template file of the artist's stays while the drawings choose no listed one over it.
  const std::string name = TemplateForDrawings(*project, candidates);
  MoveToTemplate(project, name, name == project->template_name ? project->template_file : "");
}

Shot* Document::ShotFor(const io::Project& project, std::string* error) {
  const std::string key = io::ProjectTemplate(project, "");  // template_file is absolute in memory
  for (const auto& [made_for, shot] : shots_) {
    if (made_for == key) return shot.get();
  }
  Result<std::unique_ptr<Shot>> created = Shot::Create(key, template_dir_.toStdString());
  if (!created) {
    if (error) *error = created.error();
    return nullptr;
  }
  shots_.emplace_back(key, std::move(*created));
  return shots_.back().second.get();
}

Status Document::TemplateRewritten(const std::string& name) {
  std::unique_ptr<Shot> remade;
  if (shot_->skeleton().name == name) {
    Result<std::unique_ptr<Shot>> created =
        Shot::Create(io::ProjectTemplate(project_, ""), template_dir_.toStdString());
    if (!created) return Error{created.error()};
    if (Status fits = io::ValidateProject(project_, (*created)->skeleton(), name); !fits) return fits;
    remade = std::move(*created);
  }
  // The old shots stay alive, out of the list: a view may hold their skeleton until it refreshes.
  for (auto it = shots_.begin(); it != shots_.end();) {
    if (it->second->skeleton().name != name) {
      ++it;
      continue;
    }
    replaced_shots_.push_back(std::move(it->second));
    it = shots_.erase(it);
  }
  if (!remade) return Status::Ok();
  shot_ = remade.get();
  shots_.emplace_back(io::ProjectTemplate(project_, ""), std::move(remade));
  template_checked_ = false;
  shot_->Update(project_);
  character_key_.clear();  // mapped afresh onto the new skeleton
  LoadCharacter();
  emit changed();
  emit currentChanged(current_);
  return Status::Ok();
}

Status Document::Reset(io::Project project, QString path) {
  const QString folder = path.isEmpty() ? QDir::currentPath() : QFileInfo(path).absolutePath();
  project.template_file = Absolute(project.template_file, folder);
  project.character = Absolute(project.character, folder);
  project.character_map = Absolute(project.character_map, folder);
  for (io::ProjectKeyframe& k : project.keyframes) {
    if (!k.image.empty()) k.image = Absolute(k.image, folder);
  }
  // Following its drawings, a project opens on the template they fit: a file written elsewhere (by a script, or
  // before the artist's template was made) may name one they do not.
  if (project.template_auto) FollowDrawings(&project);
  std::string error;
  Shot* shot = ShotFor(project, &error);
  if (!shot) return Error{error};
  if (Status valid = io::ValidateProject(project, shot->skeleton(), path.toStdString()); !valid) return valid;
  shot_ = shot;
  project_ = std::move(project);
  template_checked_ = false;
  shot_->Update(project_);
  character_key_.clear();  // read afresh: the character may have been exported again since
  LoadCharacter();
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
  io::Project on_disk = project_;
  const QString folder = QFileInfo(path).absolutePath();
  on_disk.template_file = Relative(on_disk.template_file, folder);
  on_disk.character = Relative(on_disk.character, folder);
  on_disk.character_map = Relative(on_disk.character_map, folder);
  for (io::ProjectKeyframe& k : on_disk.keyframes) k.image = Relative(k.image, folder);
  return io::WriteFileAtomically(path.toStdString(), io::ProjectToJson(on_disk, skeleton()));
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
  // The template the drawings fit: only drawings can change it, so an edit of pins or settings skips the search.
  if (next.template_auto && !(template_checked_ && SameDrawings(next, project_))) {
    FollowDrawings(&next);
  }
  const Shot* shot = ShotFor(next);
  if (!shot || !io::ValidateProject(next, shot->skeleton(), "edit").ok()) return false;
  undo_.push(new SnapshotCommand(this, project_, std::move(next), text, merge_id));  // redo() applies it
  template_checked_ = project_.template_auto;
  return true;
}

bool Document::ChooseTemplate(const std::string& name) {
  return Edit(name.empty() ? tr("Template from the drawing") : tr("Template %1").arg(QString::fromStdString(name)),
              [&](io::Project& p) {
                const bool was_auto = p.template_auto;
                const std::string was = io::ProjectTemplate(p, "");
                p.template_auto = name.empty();
                if (!name.empty()) MoveToTemplate(&p, name);
                return p.template_auto != was_auto || io::ProjectTemplate(p, "") != was;
              });
}

Status Document::ChooseTemplateFile(const QString& path) {
  // The project file holds only a template file ending in .json (docs/project-file.md): one it could not open
  // again would be work lost.
  if (!io::IsTemplateFileName(path.toStdString()))
    return Error{path.toStdString() + ": a template file's name ends in .json"};
  io::Project on_it = project_;
  on_it.template_file = Absolute(path.toStdString(), QDir::currentPath());
  std::string error;
  const Shot* shot = ShotFor(on_it, &error);  // read before the edit, so a file that does not load changes nothing
  if (!shot) return Error{error};
  const std::string name = shot->skeleton().name;
  Edit(tr("Template %1").arg(QFileInfo(path).fileName()), [&](io::Project& p) {
    const bool was_auto = p.template_auto;
    const std::string was = io::ProjectTemplate(p, "");
    p.template_auto = false;
    MoveToTemplate(&p, name, on_it.template_file);
    return p.template_auto != was_auto || io::ProjectTemplate(p, "") != was;
  });
  return Status::Ok();
}

void Document::Apply(const io::Project& project) {
  template_checked_ = false;  // an undo may go back to a project as opened
  // The orbit view is a view setting, not an edit: undo does not turn it back.
  const double yaw = project_.orbit_yaw_deg, pitch = project_.orbit_pitch_deg;
  project_ = project;
  project_.orbit_yaw_deg = yaw;
  project_.orbit_pitch_deg = pitch;
  // Undo and redo cross template changes too: the edit made that template's shot, which is kept.
  shot_ = ShotFor(project_);
  KS_CHECK(shot_ != nullptr, "a project's template has no shot");
  shot_->Update(project_);
  LoadCharacter();
  // The current keyframe is brought into range before anyone hears of the change: a view refreshed with the last
  // keyframe deleted would index past the end.
  const int clamped =
      project_.keyframes.empty() ? -1 : std::clamp(current_, 0, static_cast<int>(project_.keyframes.size()) - 1);
  const bool moved = clamped != current_;
  current_ = clamped;
  emit changed();
  if (moved) emit currentChanged(current_);
}

void Document::LoadCharacter() {
  const std::string key = project_.character + "\n" + project_.character_map + "\n" + io::ProjectTemplate(project_, "");
  if (key == character_key_) return;
  character_key_ = key;
  character_.reset();
  character_problem_.clear();
  if (project_.character.empty()) return;
  Result<std::unique_ptr<retarget::CharacterPoser>> poser =
      ReadCharacterPoser(project_.character, project_.character_map, skeleton());
  if (poser) {
    character_ = std::move(*poser);
  } else {
    character_problem_ = QString::fromStdString(poser.error());
  }
}

Status Document::SetCharacter(const QString& path, const QString& map_path) {
  const auto absolute_of = [](const QString& p) {
    return p.isEmpty() ? std::string() : Absolute(p.toStdString(), QDir::currentPath());
  };
  const std::string absolute = absolute_of(path), map = absolute.empty() ? std::string() : absolute_of(map_path);
  if (absolute == project_.character && map == project_.character_map) return Status::Ok();
  if (!absolute.empty()) {
    // Read before the edit, so a character that does not load leaves the project as it was; the edit then finds
    // it read.
    Result<std::unique_ptr<retarget::CharacterPoser>> poser = ReadCharacterPoser(absolute, map, skeleton());
    if (!poser) return Error{poser.error()};
    character_ = std::move(*poser);
    character_key_ = absolute + "\n" + map + "\n" + io::ProjectTemplate(project_, "");
    character_problem_.clear();
  }
  const QString text =
      absolute.empty() ? tr("No character")
      : absolute == project_.character
          ? (map.empty() ? tr("Bone map by names") : tr("Bone map %1").arg(QFileInfo(map_path).fileName()))
          : tr("Character %1").arg(QFileInfo(path).fileName());
  Edit(text, [&](io::Project& p) {
    p.character = absolute;
    p.character_map = map;
    return true;
  });
  return Status::Ok();
}

void Document::SetOrbit(double yaw_deg, double pitch_deg) {
  project_.orbit_yaw_deg = yaw_deg;
  project_.orbit_pitch_deg = pitch_deg;
}

QString Document::BaseDir() const { return path_.isEmpty() ? QDir::currentPath() : QFileInfo(path_).absolutePath(); }

std::vector<std::string> Document::FilesRead() const {
  std::vector<std::string> files = {path_.toStdString(), project_.template_file, project_.character,
                                    project_.character_map};
  const QDir base(BaseDir());
  for (const io::ProjectKeyframe& k : project_.keyframes) {
    if (!k.image.empty()) files.push_back(base.filePath(QString::fromStdString(k.image)).toStdString());
  }
  std::erase_if(files, [](const std::string& f) { return f.empty(); });
  return files;
}

}  // namespace keysketch::app
