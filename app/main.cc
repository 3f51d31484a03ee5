// keysketch-app: the desktop app. `keysketch-app [PROJECT.keysketch | PAGE-IMAGES... | FIGURES.json...]`; with no
// arguments the first run opens the bundled example. `--screenshot out.png` and `--export anim.glb` run it in
// batch (they work without a display, with QT_QPA_PLATFORM=offscreen).
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>

#include "keysketch/io/data_folder.h"
#include "keysketch/scan/scan.h"
#include "keysketch/version.h"
#include "main_window.h"

namespace {

QString TemplateDir() {
  const QByteArray env = qgetenv("KEYSKETCH_TEMPLATES");
  return env.isEmpty() ? QString::fromStdString(keysketch::io::DataFolder() + "/templates")
                       : QString::fromLocal8Bit(env);
}

QString ExampleProject() {
  return QString::fromStdString(keysketch::io::DataFolder() + "/examples/jumping-jacks.keysketch");
}

int Fail(const QString& message) {
  std::fprintf(stderr, "keysketch-app: %s\n", qPrintable(message));
  return 2;
}

}  // namespace

// An event handler that runs out of memory (a huge import, a runaway project) or meets any other exception
// must not take the work with it: the exception stops at the event, the work is autosaved and the user is told.
class Application : public QApplication {
 public:
  using QApplication::QApplication;
  keysketch::app::MainWindow* window = nullptr;

  bool notify(QObject* receiver, QEvent* event) override {
    try {
      return QApplication::notify(receiver, event);
    } catch (const std::bad_alloc&) {
      Report("KeySketch ran out of memory doing that; nothing was changed by it.");
    } catch (const std::exception& e) {
      Report(QString("KeySketch stopped doing that: %1").arg(e.what()));
    }
    return false;
  }

 private:
  void Report(const QString& message) {
    std::fprintf(stderr, "keysketch-app: %s\n", qPrintable(message));
    if (!window) return;
    window->WriteAutosave();
    window->ShowError(message + " Your work is autosaved.");
  }
};

int main(int argc, char** argv) {
  Application app(argc, argv);
  QApplication::setApplicationName("KeySketch");
  QApplication::setOrganizationName("KeySketch");
  QApplication::setApplicationVersion(KEYSKETCH_VERSION);
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "KeySketch: draw stick-figure keyframes (or import scans), choose each 3D pose from the suggestions, "
      "preview the animation and export it (BVH, glTF).");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument(
      "files", "A project (.keysketch), page images (.png .jpg .tif .bmp) or figure files (.json)", "[files...]");
  QCommandLineOption screenshot("screenshot", "Write a picture of the window to <png> and quit (batch).", "png");
  QCommandLineOption export_to("export", "Export the animation to <file> (.bvh, .glb, .gltf) and quit (batch).",
                               "file");
  QCommandLineOption no_example("no-example", "Start with an empty project, even on the first run.");
  QCommandLineOption character(
      "character",
      "Show and export the animation on the character in <file> (.glb, .gltf, .bvh), as File > Character does.",
      "file");
  QCommandLineOption map("map",
                         "Map the character's bones with the bone map in <file> (docs/retargeting.md), as File > "
                         "Character's bone map does; without it, by the bones' names or the tree's shape.",
                         "file");
  parser.addOptions({screenshot, export_to, no_example, character, map});
  parser.process(app);
  const bool batch = parser.isSet(screenshot) || parser.isSet(export_to);

  keysketch::app::MainWindow window(TemplateDir());
  app.window = &window;
  window.SetBatch(batch);
  const QStringList files = parser.positionalArguments();
  QSettings settings;
  if (!files.isEmpty()) {
    QStringList images, figures;
    for (const QString& f : files) {
      if (f.endsWith(".keysketch", Qt::CaseInsensitive)) {
        if (files.size() > 1) return Fail("give one project, or images and figure files, not both");
        if (!window.OpenProject(f)) return Fail(window.lastError());
      } else if (keysketch::scan::IsImagePath(f.toStdString())) {
        images << f;
      } else if (f.endsWith(".json", Qt::CaseInsensitive)) {
        figures << f;
      } else {
        return Fail(f + ": not a project, page image or figure file");
      }
    }
    if (!figures.isEmpty() && !window.ImportFigures(figures)) return Fail(window.lastError());
    if (!images.isEmpty() && !window.ImportImages(images) && batch) return Fail(window.lastError());
  } else if (!batch && window.RecoverAutosave()) {
    // Work lost in a crash came back; a project opened by name offers its own (MainWindow::OpenProject).
  } else if (!parser.isSet(no_example) && !settings.value("first_run_done").toBool() &&
             QFile::exists(ExampleProject())) {
    window.OpenProject(ExampleProject());
  }
  if (!batch) settings.setValue("first_run_done", true);
  if (parser.isSet(map) && !parser.isSet(character))
    return Fail("--map maps a character's bones: give --character too");
  if (parser.isSet(character) && !window.ChooseCharacter(parser.value(character), parser.value(map)) && batch)
    return Fail(window.lastError());

  if (parser.isSet(export_to)) {
    if (!window.ExportAnimation(parser.value(export_to))) return Fail(window.lastError());
    std::printf("%s\n", qPrintable(window.statusBar()->currentMessage()));
  }
  if (parser.isSet(screenshot)) {
    window.show();
    QApplication::processEvents();
    const QString path = parser.value(screenshot);
    if (!window.grab().save(path)) return Fail(path + ": cannot write the picture");
    std::printf("wrote a %dx%d picture of the window to %s\n", window.width(), window.height(), qPrintable(path));
  }
  if (batch) return 0;
  window.RestoreLayout();
  window.show();
  return app.exec();
}
