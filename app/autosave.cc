#include "autosave.h"

#include <QCoreApplication>
#include <QCryptographicHash>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <algorithm>

#include "keysketch/io/atomic_file.h"

namespace keysketch::app {
namespace {

constexpr char kSuffix[] = ".keysketch";

// A lock on `autosave` for this window, or null when a running window holds it already. Time never makes a lock
// stale (staleLockTime 0): only its window's process ending does.
std::unique_ptr<QLockFile> TryLock(const QString& autosave) {
  auto lock = std::make_unique<QLockFile>(autosave + ".lock");
  lock->setStaleLockTime(0);
  if (!lock->tryLock(0)) return nullptr;
  return lock;
}

QString ProjectPathOf(const QString& autosave) {
  QFile file(autosave + ".path");
  if (!file.open(QIODevice::ReadOnly)) return QString();
  return QString::fromUtf8(file.readAll());
}

}  // namespace

Autosave::Autosave(QString folder) : folder_(std::move(folder)) {}

Autosave::~Autosave() = default;  // the lock goes; the file stays for recovery unless Discard()ed

QString Autosave::PathFor(const QString& project_path) const {
  if (project_path.isEmpty()) {
    // Unsaved work: one file per window of this process.
    static int windows = 0;
    return QDir(folder_).filePath(
        QStringLiteral("untitled-%1-%2%3").arg(QCoreApplication::applicationPid()).arg(++windows).arg(kSuffix));
  }
  const QByteArray key = QFileInfo(project_path).absoluteFilePath().toUtf8();
  const QString hash = QCryptographicHash::hash(key, QCryptographicHash::Sha1).toHex().left(16);
  return QDir(folder_).filePath("project-" + hash + kSuffix);
}

void Autosave::Own(const QString& project_path) {
  lock_.reset();
  owned_ = PathFor(project_path);
  QDir().mkpath(folder_);
  lock_ = TryLock(owned_);
  if (!lock_) {  // the project is open in another window, which autosaves it there: this one writes its own
    owned_ = PathFor(QString());
    lock_ = TryLock(owned_);
  }
}

void Autosave::Adopt(const QString& autosave) {
  lock_.reset();
  owned_ = autosave;
  lock_ = TryLock(owned_);
}

bool Autosave::Write(const QByteArray& bytes, const QString& project_path, QString* error) {
  if (owned_.isEmpty()) Own(project_path);
  QDir().mkpath(folder_);
  for (const auto& [path, content] : {std::pair{owned_ + ".path", project_path.toUtf8()}, std::pair{owned_, bytes}}) {
    if (Status written = io::WriteFileAtomically(path.toStdString(), content.toStdString()); !written) {
      *error = QString::fromStdString(written.error());
      return false;
    }
  }
  return true;
}

void Autosave::Discard() {
  if (owned_.isEmpty()) return;
  Remove(owned_);
  lock_.reset();
  owned_.clear();
}

void Autosave::Remove(const QString& autosave) {
  QFile::remove(autosave);
  QFile::remove(autosave + ".path");
}

std::vector<Autosave::Orphan> Autosave::Orphans() const {
  std::vector<Orphan> orphans;
  const QFileInfoList files = QDir(folder_).entryInfoList({QString("*") + kSuffix}, QDir::Files);
  for (const QFileInfo& file : files) {
    if (file.absoluteFilePath() == QFileInfo(owned_).absoluteFilePath()) continue;
    if (!TryLock(file.absoluteFilePath())) continue;  // a running window's
    orphans.push_back({file.absoluteFilePath(), ProjectPathOf(file.absoluteFilePath()), file.lastModified()});
  }
  std::sort(orphans.begin(), orphans.end(), [](const Orphan& a, const Orphan& b) { return a.written > b.written; });
  return orphans;
}

std::optional<Autosave::Orphan> Autosave::NewerThan(const QString& project_path) const {
  const QFileInfo autosave(PathFor(project_path));
  if (!autosave.exists() || autosave.absoluteFilePath() == QFileInfo(owned_).absoluteFilePath()) return std::nullopt;
  if (!TryLock(autosave.absoluteFilePath())) return std::nullopt;
  const QFileInfo project(project_path);
  if (project.exists() && autosave.lastModified() <= project.lastModified()) return std::nullopt;
  return Orphan{autosave.absoluteFilePath(), project_path, autosave.lastModified()};
}

}  // namespace keysketch::app
