// The open project and what it evaluates to (its Shot). Every edit goes through Edit(), which pushes an undoable
// snapshot of the project onto the undo stack and brings the shot up to date; views listen to changed().
#pragma once

#include <QObject>
#include <QString>
#include <QUndoStack>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "keysketch/io/project_file.h"
#include "keysketch/retarget/character_pose.h"
#include "keysketch/shot/shot.h"

namespace keysketch::app {

class Document : public QObject {
  Q_OBJECT

 public:
  explicit Document(QString template_dir, QObject* parent = nullptr);

  // Replaces the whole document (no undo): a new, opened or recovered project. Fails, saying why, when its
  // template cannot be loaded.
  Status Reset(io::Project project, QString path);
  Status Open(const QString& path);
  // Saves atomically to `path` (the document's path from then on).
  Status Save(const QString& path);
  // Writes the project to `path` atomically without changing the document's path or clean state (autosave).
  Status WriteCopy(const QString& path) const;

  const io::Project& project() const { return project_; }
  const ShotResult& evaluation() const { return shot_->result(); }
  const Shot& shot() const { return *shot_; }
  const Skeleton& skeleton() const { return shot_->skeleton(); }
  const QString& path() const { return path_; }
  QString template_dir() const { return template_dir_; }
  // The bundled templates, then the artist's own (io::UserTemplateFolder()), in the order the automatic choice
  // tries them; `bundled_count()` of them are bundled.
  const std::vector<Skeleton>& templates() const { return templates_; }
  size_t bundled_count() const { return bundled_count_; }
  // Reads the artist's templates again (one was made); emits templatesChanged.
  void ReloadTemplates();
  // Reads them again when their folder changed since (a template made or removed outside the app, by `keysketch
  // template from-drawing` or in a file manager), and moves a project that follows its drawings onto the one they
  // now fit. True when the folder had changed.
  bool ReloadTemplatesIfChanged();
  // Puts the project on template `name` chosen by the artist (one undoable step; the project's labelings and
  // pins are dropped), or with an empty name lets the template follow the drawings again. False when nothing
  // changed.
  bool ChooseTemplate(const std::string& name);
  // Puts the project on the artist's own template, the template file at `path` (`keysketch template
  // from-drawing`), as ChooseTemplate does; the project holds its path as it holds the character's. Fails, saying
  // why, when the file does not load; nothing changes then.
  Status ChooseTemplateFile(const QString& path);
  // After template `name`'s file was written again (remade from a drawing): every shot made from it is made
  // again, the project's own at once, so its keyframes are posed on the new template. The undo history keeps its
  // steps: they hold keyframes and a template's name, which now stands for the new one. Fails, saying why, when
  // the new file does not load for the project or its keyframes do not fit it; nothing changes then.
  Status TemplateRewritten(const std::string& name);
  QUndoStack* undo_stack() { return &undo_; }
  bool modified() const { return !undo_.isClean(); }

  // The keyframe being edited, or -1 when there is none.
  int current() const { return current_; }
  void SetCurrent(int keyframe);

  // Applies `change` to a copy of the project and pushes it as one undoable step named `text`. Commands with the
  // same non-negative `merge_id` in a row merge into one step (a dragged joint, a slider). Returns false and
  // changes nothing when `change` returns false or leaves the project invalid.
  bool Edit(const QString& text, const std::function<bool(io::Project&)>& change, int merge_id = -1);

  // The folder image paths are relative to: the project file's, or the working folder for a new project.
  QString BaseDir() const;
  // Every file the project reads: its own file, its template file, its keyframes' images, its character and the
  // character's map. An export or a picture must not be written over any of them.
  std::vector<std::string> FilesRead() const;

  // The user's character (File › Character…), read and mapped onto the template, or null: none is chosen, or it
  // does not load (character_problem() says why, naming the file). The project holds its absolute path in memory
  // and the path relative to the project's folder on disk.
  const retarget::CharacterPoser* character() const { return character_.get(); }
  const QString& character_problem() const { return character_problem_; }
  // Puts the project on the character at `path` (one undoable step), after reading and mapping it with the bone
  // map file `map_path`, or with the map chosen from its bone names or shape when that is empty; an empty path
  // goes back to the template's skeleton. Fails, saying why, when the character does not load or the map does not
  // fit it; nothing changes then.
  Status SetCharacter(const QString& path, const QString& map_path = QString());
  // The orbit view's angles, saved with the project; no undo step and no change to modified().
  void SetOrbit(double yaw_deg, double pitch_deg);

  // Called by the undo commands: sets the project and updates the shot (which recomputes only what changed).
  void Apply(const io::Project& project);

 signals:
  void changed();  // the project or its evaluation changed
  void currentChanged(int keyframe);
  void pathChanged(const QString& path);
  void templatesChanged();

 private:
  // The shot for the template io::Project::template_name names (bundled) or `template_file` holds, made on first
  // use and kept (a view may hold its skeleton); null when the template does not load, with `error` saying why.
  Shot* ShotFor(const io::Project& project, std::string* error = nullptr);
  // Moves a project that follows its drawings (template_auto) onto the template they fit (TemplateForDrawings).
  void FollowDrawings(io::Project* project) const;
  // Reads and maps project_'s character when it or the template changed.
  void LoadCharacter();

  QString template_dir_;
  std::vector<Skeleton> templates_;
  size_t bundled_count_ = 0;
  QString own_templates_stamp_;  // the artist's template folder as last read (FolderStamp)
  std::vector<std::pair<std::string, std::unique_ptr<Shot>>> shots_;  // by io::ProjectTemplate
  Shot* shot_ = nullptr;                                              // the current template's, one of shots_
  std::vector<std::unique_ptr<Shot>> replaced_shots_;  // made from a template file since rewritten, kept for the views
  io::Project project_;
  QString path_;
  QUndoStack undo_;
  int current_ = -1;
  std::unique_ptr<retarget::CharacterPoser> character_;
  std::string character_key_;  // the path and template character_ was made for
  QString character_problem_;
  // project_ came from an Edit that chose its template from its drawings (project_.template_auto).
  bool template_checked_ = false;
};

}  // namespace keysketch::app
