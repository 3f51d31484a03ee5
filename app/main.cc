// keysketch-app: the desktop app. `keysketch-app [PROJECT.keysketch | PAGE-IMAGES... | FIGURES.json...]`; with no
// arguments the first run opens the bundled example. `--screenshot out.png` and `--export anim.glb` run it in
// batch (they work without a display, with QT_QPA_PLATFORM=offscreen).
#include <QApplication>
#include <QBuffer>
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
#include <optional>

#include "keysketch/io/atomic_file.h"
#include "keysketch/io/data_folder.h"
#include "keysketch/io/output_check.h"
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

namespace {

// What the command line asks for; a batch run (a screenshot or an export) quits when done.
struct CommandLine {
  QStringList files;
  std::optional<QString> screenshot, export_to, character, map;
  bool no_example = false;
  bool force = false;
  bool batch() const { return screenshot || export_to; }
};

CommandLine ParseCommandLine(const QApplication& app) {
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
  QCommandLineOption force("force", "Replace a batch output (--export, --screenshot) even when it is read-only.");
  parser.addOptions({screenshot, export_to, no_example, character, map, force});
  parser.process(app);
  CommandLine c;
  c.files = parser.positionalArguments();
  auto value = [&](const QCommandLineOption& o) {
    return parser.isSet(o) ? std::optional<QString>(parser.value(o)) : std::nullopt;
  };
  c.screenshot = value(screenshot);
  c.export_to = value(export_to);
  c.character = value(character);
  c.map = value(map);
  c.no_example = parser.isSet(no_example);
  c.force = parser.isSet(force);
  return c;
}

// Opens the project, or imports the images and figure files, the command line names; without any, recovers lost
// work or opens the example on the first run. 0, or the exit code of a failure said on stderr.
int OpenFiles(keysketch::app::MainWindow& window, const CommandLine& c) {
  QSettings settings;
  if (!c.files.isEmpty()) {
    QStringList images, figures;
    for (const QString& f : c.files) {
      if (f.endsWith(".keysketch", Qt::CaseInsensitive)) {
        if (c.files.size() > 1) return Fail("give one project, or images and figure files, not both");
        // Opened from a file manager, a project that does not open must not close the app unseen: the window
        // stays, saying why (ShowError's dialog); only a batch run stops.
        if (!window.OpenProject(f)) {
          if (c.batch()) return Fail(window.lastError());
          Fail(window.lastError());  // said on the terminal too, for whoever started it there
        }
      } else if (keysketch::scan::IsImagePath(f.toStdString())) {
        images << f;
      } else if (f.endsWith(".json", Qt::CaseInsensitive)) {
        figures << f;
      } else {
        return Fail(f + ": not a project, page image or figure file");
      }
    }
    if (!figures.isEmpty() && !window.ImportFigures(figures)) {
      if (c.batch()) return Fail(window.lastError());
      Fail(window.lastError());
    }
    if (!images.isEmpty() && !window.ImportImages(images) && c.batch()) return Fail(window.lastError());
  } else if (!c.batch() && window.RecoverAutosave()) {
    // Work lost in a crash came back; a project opened by name offers its own (MainWindow::OpenProject).
  } else if (!c.no_example && !settings.value("first_run_done").toBool() && QFile::exists(ExampleProject())) {
    window.OpenProject(ExampleProject());
  }
  if (!c.batch()) settings.setValue("first_run_done", true);
  return 0;
}

// Whether the batch outputs may be written: neither is a file the run reads (the project, its images, the
// character), nor the other output, nor read-only without --force; the picture is a PNG. Empty, or why not.
QString CheckBatchOutputs(keysketch::app::MainWindow& window, const CommandLine& c) {
  std::vector<std::string> inputs = window.document()->FilesRead();
  for (const QString& f : c.files) inputs.push_back(f.toStdString());
  for (const auto& f : {c.character, c.map}) {
    if (f) inputs.push_back(f->toStdString());
  }
  if (c.screenshot && c.export_to && keysketch::io::SameFile(c.screenshot->toStdString(), c.export_to->toStdString())) {
    return *c.screenshot + ": given for both --export and --screenshot; each needs its own file";
  }
  if (c.screenshot) {
    const keysketch::Status named = keysketch::io::CheckOutputName(
        c.screenshot->toStdString(), ".png", "not a PNG file name (.png); the picture of the window is written as PNG");
    if (!named) return QString::fromStdString(named.error());
  }
  for (const auto& output : {c.export_to, c.screenshot}) {
    if (!output) continue;
    if (const keysketch::Status ok = keysketch::io::CheckOutput(output->toStdString(), inputs, c.force); !ok) {
      return QString::fromStdString(ok.error());
    }
  }
  return {};
}

// The picture of the window as PNG, written atomically: a failure leaves the old file as it was.
QString WriteScreenshot(keysketch::app::MainWindow& window, const QString& path) {
  QByteArray png;
  QBuffer buffer(&png);
  buffer.open(QIODevice::WriteOnly);
  if (!window.grab().save(&buffer, "PNG")) return path + ": cannot draw the picture of the window";
  const keysketch::Status written = keysketch::io::WriteFileAtomically(path.toStdString(), png.toStdString());
  return written ? QString() : QString::fromStdString(written.error());
}

// The batch work: the export, then the picture of the window. 0, or the exit code of a failure.
int RunBatch(keysketch::app::MainWindow& window, const CommandLine& c) {
  if (const QString refused = CheckBatchOutputs(window, c); !refused.isEmpty()) return Fail(refused);
  if (c.export_to) {
    if (!window.ExportAnimation(*c.export_to)) return Fail(window.lastError());
    std::printf("%s\n", qPrintable(window.statusBar()->currentMessage()));
  }
  if (c.screenshot) {
    window.show();
    QApplication::processEvents();
    if (const QString failed = WriteScreenshot(window, *c.screenshot); !failed.isEmpty()) return Fail(failed);
    std::printf("wrote a %dx%d picture of the window to %s\n", window.width(), window.height(),
                qPrintable(*c.screenshot));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Application app(argc, argv);
  QApplication::setApplicationName("KeySketch");
  QApplication::setOrganizationName("KeySketch");
  QApplication::setApplicationVersion(KEYSKETCH_VERSION);
  const CommandLine c = ParseCommandLine(app);
  keysketch::app::MainWindow window(TemplateDir());
  app.window = &window;
  window.SetBatch(c.batch());
  if (const int failed = OpenFiles(window, c)) return failed;
  if (c.map && !c.character) return Fail("--map maps a character's bones: give --character too");
  if (c.character && !window.ChooseCharacter(*c.character, c.map.value_or(QString())) && c.batch())
    return Fail(window.lastError());
  if (c.batch()) return RunBatch(window, c);
  window.RestoreLayout();
  window.show();
  return app.exec();
}
