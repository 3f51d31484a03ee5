// Autosave: one file per project (and per unsaved window), so two windows never share one and opening a project
// after a crash finds its own lost work. A window holds a lock on the autosave it writes; an autosave nobody
// holds (its window closed without cleaning up: a crash, a kill) is what can be recovered.
#pragma once

#include <QDateTime>
#include <QLockFile>
#include <QString>
#include <memory>
#include <optional>
#include <vector>

namespace keysketch::app {

class Autosave {
 public:
  // Autosaves live in `folder` (the app's data folder in use; a test folder in tests).
  explicit Autosave(QString folder);
  ~Autosave();

  // The autosave file for the project at `project_path`, or for this window's unsaved project when it is empty.
  QString PathFor(const QString& project_path) const;
  // Takes the autosave for `project_path` as this window's: later Write()s go there, Discard() removes it. Another
  // running window holding it keeps it; this window then writes one of its own.
  void Own(const QString& project_path);
  // Takes an orphan (below) as this window's, after its work was recovered.
  void Adopt(const QString& autosave);
  // Writes `bytes` to the owned autosave, atomically, with the project's path beside it. False, saying why, on
  // failure.
  bool Write(const QByteArray& bytes, const QString& project_path, QString* error);
  // Removes the owned autosave: the work is saved, or knowingly discarded.
  void Discard();
  const QString& owned() const { return owned_; }

  struct Orphan {
    QString autosave;      // the autosave file
    QString project_path;  // the project it belongs to; empty for unsaved work
    QDateTime written;
  };
  // Autosaves no running window holds, newest first.
  std::vector<Orphan> Orphans() const;
  // The orphaned autosave of `project_path` when it is newer than the project file (or the file is gone).
  std::optional<Orphan> NewerThan(const QString& project_path) const;
  // Removes an orphan that was offered and declined.
  static void Remove(const QString& autosave);

 private:
  QString folder_;
  QString owned_;
  std::unique_ptr<QLockFile> lock_;
};

}  // namespace keysketch::app
