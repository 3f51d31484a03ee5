// MainWindow: projects, imports, exports, the character, autosave and recent files.
#include "main_window.h"

#include <QApplication>
#include <QDir>
#include <QEventLoop>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QLocale>
#include <QMenu>
#include <QMessageBox>
#include <QProgressDialog>
#include <QSettings>
#include <QStandardPaths>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>

#include "keysketch/io/atomic_file.h"
#include "keysketch/io/data_folder.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/output_check.h"
#include "keysketch/io/project_file.h"
#include "keysketch/io/template_file.h"
#include "keysketch/scan/scan.h"
#include "keysketch/shot/shot_export.h"
#include "keysketch/shot/template_from_drawing.h"
#include "main_window_helpers.h"
#include "page_reader.h"

namespace keysketch::app {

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
  // A scan the project traces over that is gone (moved, renamed, a folder or a device in its place) leaves the
  // drawing as it was; the artist is told which, not left with a blank page behind it.
  QStringList missing;
  const QDir base(document_.BaseDir());
  const std::vector<io::ProjectKeyframe>& keyframes = document_.project().keyframes;
  for (size_t k = 0; k < keyframes.size(); ++k) {
    if (keyframes[k].image.empty()) continue;
    const QFileInfo image(base.filePath(Q(keyframes[k].image)));
    if (!image.isFile() || !image.isReadable()) {
      missing << tr("keyframe %1's %2").arg(k + 1).arg(base.relativeFilePath(Q(keyframes[k].image)));
    }
  }
  QStringList problems;
  if (!document_.character_problem().isEmpty()) {
    problems << tr("its character does not load: %1").arg(document_.character_problem());
  }
  if (!missing.isEmpty()) {
    problems << tr("these page images are not there to trace over (the drawings are kept): %1").arg(missing.join(", "));
  }
  if (!problems.isEmpty()) {
    ShowError(tr("Opened %1, but %2").arg(path, problems.join("; and ")));
  } else {
    ShowStatus(keyframes.size() == 1 ? tr("Opened %1: 1 keyframe").arg(path)
                                     : tr("Opened %1: %2 keyframes").arg(path).arg(keyframes.size()));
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

std::optional<PageRead> MainWindow::ReadPageWaiting(const QString& path, QProgressDialog* progress) const {
  scan::ScanOptions options;
  options.max_pixels = MaxPagePixels();
  options.max_pixels_setting = Std(tr("File › Largest page to read"));
  // The project's template first; following the drawings, the others after it (the edit that adds the keyframes
  // then moves the project to the template the page's figures fit).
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
  connect(progress, &QProgressDialog::canceled, &wait, &QEventLoop::quit);
  watcher.setFuture(job);
  if (!job.isFinished()) wait.exec(QEventLoop::ExcludeUserInputEvents);
  if (!job.isFinished()) return std::nullopt;
  return job.result();
}

std::vector<io::ProjectKeyframe> MainWindow::PageKeyframes(PageRead* page, const QString& path, int* frame) const {
  // Each figure read is a keyframe; each refused keeps its place as a keyframe with no drawing, the page to draw
  // it over and the reason, so the keys after it keep their timing.
  std::vector<io::ProjectKeyframe> keyframes;
  const QString image = QFileInfo(path).absoluteFilePath();  // relative to the project's folder when saved
  std::vector<Figure>& read = *page->figures;
  const std::vector<scan::RefusedFigure>& refused = page->info.refused;
  const size_t total = read.size() + refused.size();
  size_t next_read = 0, next_refused = 0;
  for (size_t position = 0; position < total; ++position) {
    io::ProjectKeyframe k;
    if (next_refused < refused.size() && refused[next_refused].position == static_cast<int>(position)) {
      k = KeyframeOf(Figure{}, *frame += kFrameStep);
      k.note = Std(tr("Not read from %1: %2; draw it over the page")
                       .arg(QFileInfo(path).fileName(), Q(refused[next_refused++].reason))
                       .left(900));  // within a note's 1000 characters, and whole characters
    } else {
      k = KeyframeOf(std::move(read[next_read++]), *frame += kFrameStep);
    }
    k.image = Std(image);
    if (page->info.rectified) {  // the canvas shows the page flattened, as the figure was read from it
      for (const auto& corner : page->info.corners_px) k.image_corners.emplace_back(corner[0], corner[1]);
      k.image_page_size = {page->info.width_px, page->info.height_px};
    }
    keyframes.push_back(std::move(k));
  }
  return keyframes;
}

bool MainWindow::AddKeyframes(const QString& undo_text, const std::vector<io::ProjectKeyframe>& added,
                              QStringList* problems) {
  if (added.empty()) return true;
  const int first = static_cast<int>(document_.project().keyframes.size());
  const bool ok = document_.Edit(undo_text, [&](io::Project& p) {
    if (p.keyframes.size() + added.size() > static_cast<size_t>(io::kMaxProjectKeyframes)) return false;
    p.keyframes.insert(p.keyframes.end(), added.begin(), added.end());
    return true;
  });
  if (!ok) {
    *problems << KeyframeLimit();
    return false;
  }
  document_.SetCurrent(first);
  return true;
}

bool MainWindow::ImportImages(const QStringList& paths) {
  std::vector<io::ProjectKeyframe> added;
  QStringList problems;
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
    std::optional<PageRead> page = ReadPageWaiting(path, &progress);
    if (!page) {
      problems << tr("Import cancelled at %1; the pages before it were imported").arg(QFileInfo(path).fileName());
      break;
    }
    for (const std::string& w : page->warnings) problems << Q(w);
    if (!page->figures) {
      problems << Q(page->figures.error());
      continue;
    }
    for (io::ProjectKeyframe& k : PageKeyframes(&*page, path, &frame)) added.push_back(std::move(k));
  }
  QApplication::restoreOverrideCursor();
  const bool shown = progress.isVisible();
  progress.setValue(static_cast<int>(paths.size()));
  progress.close();
  if (shown) activateWindow();  // the keys go to the window again, not to the closed dialog
  if (!added.empty() && AddKeyframes(tr("Import %1 keyframes").arg(added.size()), added, &problems)) {
    canvas_->FitFigure();  // a figure on a sheet of several, or on a big page, fills the view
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
  QStringList problems;
  if (!AddKeyframes(tr("Import figures"), added, &problems)) {
    ShowError(problems.join("\n"));
    return false;
  }
  return true;
}

bool MainWindow::ChooseTemplateFile(const QString& path) {
  if (const Status chosen = document_.ChooseTemplateFile(path); !chosen) {
    ShowError(Q(chosen.error()));
    return false;
  }
  ShowStatus(tr("Posing on template %1 from %2").arg(Q(document_.skeleton().name), QFileInfo(path).fileName()));
  return true;
}

bool MainWindow::MakeTemplateFromKeyframe(const QString& chosen) {
  // A template file's name ends in .json (a project holds no other): the dialog may give the name without it.
  const QString path = io::IsTemplateFileName(Std(chosen)) ? chosen : chosen + ".json";
  const int k = document_.current();
  if (k < 0 || document_.project().keyframes[k].figure.joints_px.size() < 2) {
    ShowError(
        tr("Draw the character in its rest pose first, limbs apart, then make its template from that "
           "keyframe"));
    return false;
  }
  // A name in use is the template of one file: that file may be written again (the template remade, for every
  // project on it), another may not take its name. A bundled template is never written over.
  const std::string name = QFileInfo(path).completeBaseName().toStdString();
  const auto& known = document_.templates();
  const auto same = std::find_if(known.begin(), known.end(), [&](const Skeleton& s) { return s.name == name; });
  QString in_use;  // the file of the template named `name`, when there is one
  if (same != known.end() && static_cast<size_t>(same - known.begin()) < document_.bundled_count()) {
    ShowError(tr("%1 is one of KeySketch's own templates: give yours another name").arg(Q(name)));
    return false;
  }
  if (same != known.end()) in_use = Q(io::UserTemplateFolder()) + "/" + Q(name) + ".json";
  const bool projects_file = name == document_.skeleton().name && !document_.project().template_file.empty();
  if (projects_file) in_use = Q(document_.project().template_file);
  const bool remake = !in_use.isEmpty();
  if (remake && QFileInfo(in_use).absoluteFilePath() != QFileInfo(path).absoluteFilePath()) {
    ShowError(projects_file ? tr("This project's template file is named %1 already: save over it to make it again, "
                                 "or give the new one another name")
                                  .arg(Q(name))
                            : tr("There is a template named %1 already in your template folder: save over it "
                                 "there to make it again, or give the new one another name")
                                  .arg(Q(name)));
    return false;
  }
  const std::string source = tr("keyframe %1").arg(k + 1).toStdString();
  Result<TemplateFromDrawing> made =
      MakeTemplateFromDrawing(document_.project().keyframes[k].figure, source, name, Std(document_.template_dir()));
  if (!made) {
    ShowError(Q(made.error()));
    return false;
  }
  // Made again, the project's own template must still fit all its keyframes.
  if (remake && name == document_.skeleton().name) {
    if (const Status fits = io::ValidateProject(document_.project(), made->made, "the project"); !fits) {
      ShowError(tr("Template %1 made again from keyframe %2 would not fit the project's other keyframes: give it "
                   "another name")
                    .arg(Q(name))
                    .arg(k + 1));
      return false;
    }
  }
  // The template written over is kept beside it as NAME.json1, as Blender keeps a .blend1: nothing is lost.
  const std::string prior_path = io::PriorFilePath(Std(path), ".");
  Status written = Status::Ok();
  for (const QString& file : {path, Q(prior_path)}) {
    if (!written || !remake || !QFileInfo::exists(file)) continue;
    QFile::remove(file + "1");
    if (!QFile::copy(file, file + "1"))
      written = Error{Std(tr("Cannot keep the template written over as %1; nothing was written")
                              .arg(QFileInfo(file + "1").fileName()))};
  }
  if (written) written = io::WriteFileAtomically(Std(path), made->template_text);
  if (written && !made->prior_text.empty()) written = io::WriteFileAtomically(prior_path, made->prior_text);
  if (!written) {
    ShowError(Q(written.error()));
    return false;
  }
  if (remake) {
    if (const Status rewritten = document_.TemplateRewritten(name); !rewritten) {
      ShowError(Q(rewritten.error()));
      return false;
    }
  }
  // In the artist's template folder it is one of their templates, chosen by name as a bundled one is.
  const QString own = QString::fromStdString(io::UserTemplateFolder());
  if (!own.isEmpty() && QFileInfo(path).absolutePath() == QDir(own).absolutePath()) {
    document_.ReloadTemplates();
    document_.ChooseTemplate(made->made.name);
  } else if (!ChooseTemplateFile(path)) {
    return false;
  }
  if (remake) {
    ShowStatus(tr("Made template %1 again from keyframe %2; the one written over is kept as %3")
                   .arg(Q(made->made.name))
                   .arg(k + 1)
                   .arg(QFileInfo(path).fileName() + "1"));
    return true;
  }
  ShowStatus(made->extra.empty()
                 ? tr("Made template %1 from keyframe %2, on %3's tree")
                       .arg(Q(made->made.name))
                       .arg(k + 1)
                       .arg(Q(made->base.name))
                 : tr("Made template %1 from keyframe %2, on %3's tree with bones of its own (%4): they have no "
                      "joint limits")
                       .arg(Q(made->made.name))
                       .arg(k + 1)
                       .arg(Q(made->base.name), Q(made->ExtraNames())));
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
  if (!IsAnimationFile(Std(path))) {
    ShowError(tr("%1: not an animation file name (.bvh, .glb or .gltf)").arg(path));
    return false;
  }
  // Never over what the project reads (its character's .glb above all): the Save dialog's question about an
  // existing file does not say that it is the character.
  if (const Status ok = io::CheckOutput(Std(path), document_.FilesRead(), /*force=*/true); !ok) {
    ShowError(Q(ok.error()));
    return false;
  }
  // The project's character, or a refusal: an export on the template's skeleton would not be what was asked for.
  const retarget::CharacterPoser* character = document_.character();
  if (!document_.project().character.empty() && !character) {
    ShowError(tr("%1: not exported: %2").arg(path, document_.character_problem()));
    return false;
  }
  ShotExportOptions options;
  options.fps = asked.fps;
  options.first_frame = asked.first_frame;
  options.last_frame = asked.last_frame;
  Result<ShotAnimation> shot =
      AnimateShot(document_.skeleton(), document_.project(), document_.evaluation(), options, Std(path));
  if (!shot) {
    ShowError(Q(shot.error()));
    return false;
  }
  Result<std::string> bytes = AnimationFileBytes(shot->animation, Std(path), character);
  if (!bytes) {
    ShowError(Q(bytes.error()));
    return false;
  }
  if (Status written = io::WriteFileAtomically(Std(path), *bytes); !written) {
    ShowError(Q(written.error()));
    return false;
  }
  const animate::Animation& a = shot->animation;
  const QString exported = tr("Exported frames %1–%2 at %3 fps to %4")
                               .arg(a.key_frames.front())
                               .arg(a.key_frames.back())
                               .arg(a.fps)
                               .arg(path);
  QStringList left_out;
  for (int k : shot->left_out) left_out << QString::number(k + 1);
  ShowStatus(left_out.isEmpty() ? exported
             : left_out.size() == 1
                 ? tr("%1; keyframe %2 has no pose yet and was left out").arg(exported, left_out[0])
                 : tr("%1; keyframes %2 have no pose yet and were left out").arg(exported, left_out.join(", ")));
  return true;
}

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

}  // namespace keysketch::app
