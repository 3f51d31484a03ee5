// MainWindow: the menus, toolbar and shortcuts.
#include "main_window.h"

#include <QAction>
#include <QCheckBox>
#include <QDir>
#include <QFileDialog>
#include <QGuiApplication>
#include <QInputDialog>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QToolBar>

#include "keysketch/io/data_folder.h"
#include "keysketch/version.h"
#include "main_window_helpers.h"
#include "onion_skin_menu.h"
#include "template_menu.h"

namespace keysketch::app {

template <typename Slot>
QAction* MainWindow::AddAction(QMenu* menu, const QString& text, const QKeySequence& key, Slot slot) {
  QAction* action = menu->addAction(text);
  if (!key.isEmpty()) {
    action->setShortcut(key);
    shortcut_actions_.append(action);
  }
  connect(action, &QAction::triggered, this, slot);
  addAction(action);  // shortcuts work with the menu bar hidden too
  return action;
}

void MainWindow::BuildActions() {
  BuildFileMenu();
  const std::vector<QAction*> tools = BuildEditMenu();
  QAction* add_key = BuildKeyframeMenu();
  TemplateFileActions files;
  files.open_file = [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Use a template file"), DialogFolder(),
                                                      tr("KeySketch templates (*.json)"));
    if (!path.isEmpty()) ChooseTemplateFile(path);
  };
  files.make_from_keyframe = [this] {
    // Kept with the artist's templates it is listed in the menu and found from the drawing; elsewhere it is a file.
    const QString own = QString::fromStdString(io::UserTemplateFolder());
    const QString folder = !own.isEmpty() && QDir().mkpath(own) ? own : DialogFolder();
    QFileDialog dialog(this, tr("New template from keyframe"), folder, tr("KeySketch templates (*.json)"));
    dialog.setAcceptMode(QFileDialog::AcceptSave);
    dialog.setDefaultSuffix("json");  // "hero" is hero.json, and the dialog asks before writing over it
    if (dialog.exec() == QDialog::Accepted && !dialog.selectedFiles().isEmpty())
      MakeTemplateFromKeyframe(dialog.selectedFiles().front());
  };
  AddTemplateMenu(menuBar(), statusBar(), &document_, files);
  BuildViewMenu();
  BuildPlaybackMenu();
  BuildHelpMenu();
  BuildToolBar(add_key, tools);
  RebuildRecentMenu();
}

void MainWindow::BuildFileMenu() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  AddProjectItems(file);
  file->addSeparator();
  AddImportExportItems(file);
  AddCharacterItems(file);
  file->addSeparator();
  AddAction(file, tr("&Quit"), QKeySequence::Quit, [this] { close(); });
}

void MainWindow::AddProjectItems(QMenu* file) {
  const auto add = [this](auto&&... args) { return AddAction(std::forward<decltype(args)>(args)...); };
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
}

void MainWindow::AddImportExportItems(QMenu* file) {
  const auto add = [this](auto&&... args) { return AddAction(std::forward<decltype(args)>(args)...); };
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
}

// The character shown and exported on, and the largest page the scan reader takes.
void MainWindow::AddCharacterItems(QMenu* file) {
  const auto add = [this](auto&&... args) { return AddAction(std::forward<decltype(args)>(args)...); };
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
}

std::vector<QAction*> MainWindow::BuildEditMenu() {
  const auto add = [this](auto&&... args) { return AddAction(std::forward<decltype(args)>(args)...); };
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
  return {draw, move, erase};
}

QAction* MainWindow::BuildKeyframeMenu() {
  const auto add = [this](auto&&... args) { return AddAction(std::forward<decltype(args)>(args)...); };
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
  return add_key;
}

void MainWindow::BuildViewMenu() {
  const auto add = [this](auto&&... args) { return AddAction(std::forward<decltype(args)>(args)...); };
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
}

void MainWindow::BuildPlaybackMenu() {
  const auto add = [this](auto&&... args) { return AddAction(std::forward<decltype(args)>(args)...); };
  QMenu* play = menuBar()->addMenu(tr("&Playback"));
  add(play, tr("&Play / pause"), QKeySequence(tr("Ctrl+Return")), [this] { SetPlaying(!playing()); });
  add(play, tr("Previous frame"), QKeySequence(tr(",")), [this] { StepFrame(-1); });
  add(play, tr("Next frame"), QKeySequence(tr(".")), [this] { StepFrame(+1); });
  add(play, tr("Previous keyframe"), QKeySequence(tr("Alt+,")), [this] { StepKeyframe(-1); });
  add(play, tr("Next keyframe"), QKeySequence(tr("Alt+.")), [this] { StepKeyframe(+1); });
  add(play, tr("&Loop"), QKeySequence(tr("L")), [this] { loop_->toggle(); });
}

void MainWindow::BuildHelpMenu() {
  const auto add = [this](auto&&... args) { return AddAction(std::forward<decltype(args)>(args)...); };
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
}

void MainWindow::BuildToolBar(QAction* add_key, const std::vector<QAction*>& tools) {
  QToolBar* bar = addToolBar(tr("Tools"));
  bar->setMovable(false);
  bar->addAction(add_key);
  bar->addSeparator();
  for (QAction* tool : tools) bar->addAction(tool);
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

}  // namespace keysketch::app
