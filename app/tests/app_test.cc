// The app as a user drives it: synthetic mouse and key events on the real widgets, offscreen.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <QClipboard>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QLabel>
#include <QListWidget>
#include <QMenu>
#include <QMimeData>
#include <QScreen>
#include <QSettings>
#include <QSignalSpy>
#include <QSlider>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <csignal>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>

#include "keysketch/animate/inbetween.h"
#include "keysketch/io/atomic_file.h"
#include "keysketch/io/bvh.h"
#include "keysketch/io/bvh_export.h"
#include "keysketch/io/data_folder.h"
#include "keysketch/io/figure_file.h"
#include "keysketch/io/project_file.h"
#include "keysketch/io/template_file.h"
#include "keysketch/retarget/character.h"
#include "keysketch/shot/template_from_drawing.h"
#include "keysketch/solve/sequence.h"
#include "main_window.h"
#include "onion_skin_menu.h"
#include "scan_pages.h"
#include "synthetic.h"
#include "timeline_widget.h"

using namespace keysketch;
using namespace keysketch::app;

namespace {

const QString kExample = QStringLiteral(KEYSKETCH_SOURCE_DIR "/examples/jumping-jacks.keysketch");

std::string Std(const QString& s) { return s.toStdString(); }

// The window at the smallest screen size the app is made for, shown, with the example open.
[[nodiscard]] bool ShowExample(MainWindow& w) {
  w.resize(1280, 800);
  w.show();
  return QTest::qWaitForWindowExposed(&w) && w.OpenProject(kExample);
}

std::string ProjectText(Document* d) { return io::ProjectToJson(d->project(), d->skeleton()); }

// Drags the mouse along page points on the canvas (a stroke), the transform re-read first as the app would show it.
void DrawStroke(CanvasWidget* canvas, const std::vector<Eigen::Vector2d>& page_points) {
  canvas->repaint();
  std::vector<QPoint> at;
  for (const Eigen::Vector2d& p : page_points) at.push_back(canvas->ToWidget(p).toPoint());
  QTest::mousePress(canvas, Qt::LeftButton, Qt::NoModifier, at.front());
  for (size_t i = 1; i < at.size(); ++i) {
    // Intermediate points along the segment, as a real drag sends them.
    for (int s = 1; s <= 4; ++s) {
      const QPoint p = at[i - 1] + (at[i] - at[i - 1]) * s / 4;
      QMouseEvent move(QEvent::MouseMove, p, canvas->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(canvas, &move);
    }
  }
  QTest::mouseRelease(canvas, Qt::LeftButton, Qt::NoModifier, at.back());
}

// A left-button drag on any widget: press, moves along the way as a real drag sends them, release.
void DragOn(QWidget* widget, QPoint from, QPoint to, int steps = 6) {
  QTest::mousePress(widget, Qt::LeftButton, Qt::NoModifier, from);
  for (int s = 1; s <= steps; ++s) {
    const QPoint p = from + (to - from) * s / steps;
    QMouseEvent move(QEvent::MouseMove, p, widget->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(widget, &move);
  }
  QTest::mouseRelease(widget, Qt::LeftButton, Qt::NoModifier, to);
}

// Opens the menu holding `action` and clicks it, as a user picks a menu entry.
void ClickMenuAction(QAction* action) {
  QMenu* menu = nullptr;
  for (QObject* o : action->associatedObjects()) {
    if (auto* m = qobject_cast<QMenu*>(o)) menu = m;
  }
  QVERIFY(menu);
  menu->popup(QPoint(40, 40));
  QVERIFY(QTest::qWaitForWindowExposed(menu));
  QTest::mouseClick(menu, Qt::LeftButton, Qt::NoModifier, menu->actionGeometry(action).center());
  QTRY_VERIFY(!menu->isVisible());
}

// Pixels of the onion skin's colours on a grab: blue (keyframes before) and green (after); `strong` counts only
// the deeply coloured ones an opaque onion skin gives.
int CountBlue(const QImage& image, bool strong = false) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QRgb p = image.pixel(x, y);
      n += qBlue(p) > qRed(p) + (strong ? 90 : 25) && qBlue(p) > qGreen(p) + 15;
    }
  }
  return n;
}
int CountGreen(const QImage& image) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QRgb p = image.pixel(x, y);
      n += qGreen(p) > qRed(p) + 25 && qGreen(p) > qBlue(p) + 25;
    }
  }
  return n;
}

// Three standing figures across an A4 landscape sheet, the middle one changed by `change`, written to `dir` as
// sheet.jpg; its path.
QString WriteSheetOfThree(const Skeleton& human, const QTemporaryDir& dir, const std::function<void(Figure*)>& change) {
  std::mt19937 random(3);
  std::vector<Figure> figures;
  for (double x : {600.0, 1754.0, 2900.0}) {
    figures.push_back(testing::DrawableStanding(human, 1300, {x, 1240}, &random));
  }
  change(&figures[1]);
  testing::PageStyle style;
  style.width_px = 3508;
  style.height_px = 2480;
  const QString page = dir.filePath("sheet.jpg");
  std::ofstream(Std(page), std::ios::binary) << testing::DrawPage(figures, style, 9).encoded;
  return page;
}

// `s`'s rest pose drawn from the front, `px` pixels to the template unit, as a keyframe.
io::ProjectKeyframe DrawnRestPose(const Skeleton& s, double px) {
  std::vector<Eigen::Vector3d> at(s.joint_count(), Eigen::Vector3d::Zero());
  for (size_t b = 0; b < s.bones.size(); ++b) {
    const Bone& bone = s.bones[b];
    at[bone.child_joint] = at[bone.parent_joint] + bone.rest_length * s.rest_pose.direction[b];
  }
  io::ProjectKeyframe key;
  for (const Eigen::Vector3d& p : at) key.figure.joints_px.emplace_back(640 + px * p.x(), 500 - px * p.y());
  for (const Bone& b : s.bones) key.figure.bones.emplace_back(b.parent_joint, b.child_joint);
  key.bone_strokes.assign(key.figure.bones.size(), 0);
  return key;
}

// `human`'s rest pose drawn with a one-bone tail from the pelvis: a tree no bundled template has.
io::ProjectKeyframe TailedRestPose(const Skeleton& human) {
  io::ProjectKeyframe key = DrawnRestPose(human, 400);
  const int pelvis = human.FindJoint("pelvis");
  key.figure.joints_px.push_back(key.figure.joints_px[pelvis] + Eigen::Vector2d(30, 60));
  key.figure.bones.emplace_back(pelvis, human.joint_count());
  key.bone_strokes.assign(key.figure.bones.size(), 0);
  return key;
}

}  // namespace

class AppTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);  // settings and autosave under a test folder
    QCoreApplication::setOrganizationName("KeySketchTest");
    QCoreApplication::setApplicationName("KeySketchTest");
    // The artist's own templates (io::UserTemplateFolder()) in a folder of the test's, never the real home's.
    QVERIFY(user_data_.isValid());
    qputenv("XDG_DATA_HOME", user_data_.path().toLocal8Bit());
  }

  // A stick figure drawn as people draw one by habit (issue 16): a body line, a head, each arm one stroke from the
  // neck bending at the elbow, each leg one stroke from the same hip point. The project moves to the `stick`
  // template it fits and the keyframe is posed; the Template menu then lets the artist choose, undoably.
  void aStickFigureDrawnByHabitIsPosedOnTheStickTemplate() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    Document* d = w.document();
    QCOMPARE(d->project().template_auto, true);
    using P = Eigen::Vector2d;
    const P head(500, 170), neck(500, 260), pelvis(500, 480);
    DrawStroke(w.canvas(), {neck, pelvis});
    DrawStroke(w.canvas(), {neck, head});
    DrawStroke(w.canvas(), {neck, P(590, 370), P(620, 480)});  // its left arm, on the image's right
    DrawStroke(w.canvas(), {neck, P(400, 350), P(350, 270)});  // its right arm, raised
    DrawStroke(w.canvas(), {pelvis, P(560, 640), P(570, 800)});
    QCOMPARE(d->project().template_name, std::string("human"));  // still drawing: nothing to decide by yet
    DrawStroke(w.canvas(), {pelvis, P(440, 640), P(420, 800)});
    const io::ProjectKeyframe& drawn = d->project().keyframes[0];
    QCOMPARE(static_cast<int>(drawn.figure.joints_px.size()), 11);
    QCOMPARE(d->project().template_name, std::string("stick"));
    QCOMPARE(d->skeleton().name, std::string("stick"));
    const KeyframeResult& result = d->evaluation().keyframes[0];
    QVERIFY2(result.posed, result.problem.c_str());
    QCOMPARE(d->skeleton().joint_names[result.labeling()[drawn.figure.joints_px.size() - 1]], std::string("r_ankle"));
    auto* label = w.findChild<QLabel*>("template-label");
    QVERIFY(label);
    QCOMPARE(label->text(), QString("Template: stick (from the drawing)"));
    // The artist chooses `human`: the drawing no longer fits, and the canvas says where it differs.
    auto* human = w.findChild<QAction*>("template-human");
    QVERIFY(human);
    human->trigger();
    QCOMPARE(d->project().template_name, std::string("human"));
    QCOMPARE(d->project().template_auto, false);
    QVERIFY(!d->evaluation().keyframes[0].posed);
    QVERIFY(!d->evaluation().keyframes[0].differences.empty());
    QCOMPARE(label->text(), QString("Template: human"));
    // Saved and opened, the choice stays; undone, the template follows the drawing again.
    QTemporaryDir dir;
    const QString path = dir.filePath("stick.keysketch");
    QVERIFY(d->Save(path).ok());
    Result<io::Project> reread = io::ReadProject(Std(path), KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(reread.ok());
    QCOMPARE(reread->template_name, std::string("human"));
    QCOMPARE(reread->template_auto, false);
    d->undo_stack()->undo();
    QCOMPARE(d->project().template_name, std::string("stick"));
    QCOMPARE(d->project().template_auto, true);
    QVERIFY(d->evaluation().keyframes[0].posed);
    QDir().mkpath(APP_TEST_ARTEFACT_DIR);
    QVERIFY(w.grab().save(APP_TEST_ARTEFACT_DIR "/stick_figure.png"));
  }

  // The artist's own template (issue 16): Template › Template File… puts the project on it, undoably; saved, the
  // project holds the file's path relative to itself, and opened again it is on that template.
  void anArtistsTemplateFileIsUsedSavedAndReopened() {
    QTemporaryDir dir;
    const Skeleton human = testing::LoadBundled("human");
    std::map<std::string, double> lengths;
    for (const Bone& b : human.bones) lengths[b.name] = 1.25 * b.rest_length;
    Result<std::string> hero =
        io::TemplateWithLengths(io::TemplateFilePath("human", KEYSKETCH_TEMPLATE_DIR), "hero", "longer bones", lengths);
    QVERIFY2(hero.ok(), hero.ok() ? "" : hero.error().c_str());
    QVERIFY(QDir(dir.path()).mkpath("characters") && QDir(dir.path()).mkpath("shots"));
    const QString hero_path = dir.filePath("characters/hero.json");
    std::ofstream(Std(hero_path)) << *hero;

    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    Document* d = w.document();
    std::mt19937 random(5);
    io::Project project;
    io::ProjectKeyframe key;
    key.figure = testing::DrawableStanding(human, 1300, {700, 900}, &random);
    key.bone_strokes.assign(key.figure.bones.size(), 0);
    project.keyframes = {key};
    QVERIFY(d->Reset(project, QString()).ok());
    QVERIFY(d->evaluation().keyframes[0].posed);

    // A file that does not load changes nothing and says why, naming it.
    const int steps = d->undo_stack()->count();
    QVERIFY(!w.ChooseTemplateFile(dir.filePath("characters/nobody.json")));
    QVERIFY(!w.ChooseTemplateFile(dir.filePath("characters/hero.txt")));
    QVERIFY2(w.lastError().endsWith("hero.txt: a template file's name ends in .json"), Std(w.lastError()).c_str());
    QCOMPARE(d->project().template_name, std::string("human"));
    QCOMPARE(d->undo_stack()->count(), steps);

    QVERIFY(w.ChooseTemplateFile(hero_path));
    QCOMPARE(d->project().template_name, std::string("hero"));
    QCOMPARE(d->project().template_auto, false);
    QCOMPARE(d->skeleton().name, std::string("hero"));
    QCOMPARE(d->skeleton().bones[4].rest_length, 1.25 * human.bones[4].rest_length);
    QVERIFY(d->evaluation().keyframes[0].posed);
    auto* label = w.findChild<QLabel*>("template-label");
    QVERIFY(label);
    QCOMPARE(label->text(), QString("Template: hero (hero.json)"));
    auto* file = w.findChild<QAction*>("template-file");
    QVERIFY(file && file->isChecked());
    QVERIFY(!w.findChild<QAction*>("template-human")->isChecked());

    const QString path = dir.filePath("shots/walk.keysketch");
    QVERIFY(d->Save(path).ok());
    std::ifstream saved(Std(path));
    const std::string text((std::istreambuf_iterator<char>(saved)), std::istreambuf_iterator<char>());
    QVERIFY2(text.find("\"template_file\": \"../characters/hero.json\"") != std::string::npos, text.c_str());
    MainWindow again(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(again.document()->Open(path).ok());
    QCOMPARE(again.document()->skeleton().name, std::string("hero"));
    QCOMPARE(again.document()->project().template_file, Std(hero_path));
    QVERIFY(again.document()->evaluation().keyframes[0].posed);

    // From the drawing again: the drawing fits `human`, which the automatic choice takes over the file.
    w.findChild<QAction*>("template-auto")->trigger();
    QCOMPARE(d->project().template_name, std::string("human"));
    QVERIFY(d->project().template_file.empty());
    QVERIFY(!file->isChecked());
    d->undo_stack()->undo();
    QCOMPARE(d->project().template_name, std::string("hero"));
    // Undone, the project is on `human` again, following the drawing.
    d->undo_stack()->undo();
    QCOMPARE(d->project().template_name, std::string("human"));
    QVERIFY(d->project().template_file.empty());
    QCOMPARE(d->project().template_auto, true);
    QVERIFY(!file->isChecked());
  }

  // Template › New Template From Keyframe (issue 16): a keyframe drawn in human's rest pose, with a tail, becomes
  // the character's own template, written with its prior beside it and used for the project, undoably.
  void aTemplateIsMadeFromAKeyframeDrawnInItsRestPose() {
    QTemporaryDir dir;
    const Skeleton human = testing::LoadBundled("human");
    const io::ProjectKeyframe key = TailedRestPose(human);
    io::Project project;
    project.keyframes = {key};

    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    Document* d = w.document();
    QVERIFY(d->Reset(project, QString()).ok());
    QVERIFY(!d->evaluation().keyframes[0].posed);  // the tail is not human's
    const QString path = dir.filePath("tailed.json");
    QVERIFY2(w.MakeTemplateFromKeyframe(dir.filePath("tailed")), Std(w.lastError()).c_str());  // .json added
    QCOMPARE(d->project().template_name, std::string("tailed"));
    QCOMPARE(d->project().template_file, Std(path));
    QCOMPARE(d->skeleton().joint_count(), human.joint_count() + 1);
    QVERIFY(d->skeleton().FindBone("extra_1") >= 0);
    // Human's proportions as drawn: every bone's length one scale of human's (the tail takes its share of the whole).

    const double scale = d->skeleton().bones[d->skeleton().FindBone("spine")].rest_length /
                         human.bones[human.FindBone("spine")].rest_length;
    for (const Bone& b : human.bones) {
      const int made = d->skeleton().FindBone(b.name);
      QVERIFY2(made >= 0 && std::abs(d->skeleton().bones[made].rest_length / b.rest_length / scale - 1) < 0.02,
               b.name.c_str());
    }
    QVERIFY(QFileInfo::exists(dir.filePath("tailed.prior.json")));
    QVERIFY2(d->evaluation().keyframes[0].posed, d->evaluation().keyframes[0].problem.c_str());
    // Made again over its file, the project stays on that file, the old one kept beside it.
    QVERIFY2(w.MakeTemplateFromKeyframe(path), Std(w.lastError()).c_str());
    QCOMPARE(d->project().template_file, Std(path));
    QVERIFY(QFileInfo::exists(path + "1"));
    QVERIFY2(d->evaluation().keyframes[0].posed, d->evaluation().keyframes[0].problem.c_str());
    // Another file of that name, elsewhere, would be a second template `tailed`: refused, nothing written.
    QTemporaryDir other;
    QVERIFY(!w.MakeTemplateFromKeyframe(other.filePath("tailed.json")));
    QVERIFY2(w.lastError().contains("This project's template file is named tailed already"),
             Std(w.lastError()).c_str());
    QVERIFY(QDir(other.path()).isEmpty());
    d->undo_stack()->undo();
    QCOMPARE(d->project().template_name, std::string("human"));

    // A keyframe that fits no template, even without a limb or two, makes nothing and says where it differs.
    io::ProjectKeyframe line;
    line.figure.joints_px = {{0, 0}, {100, 0}, {200, 0}};
    line.figure.bones = {{0, 1}, {1, 2}};
    line.bone_strokes = {0, 0};
    project.keyframes = {line};
    QVERIFY(d->Reset(project, QString()).ok());
    QVERIFY(!w.MakeTemplateFromKeyframe(dir.filePath("line.json")));
    QVERIFY2(w.lastError().contains("keyframe 1: the figure does not branch yet"), Std(w.lastError()).c_str());
    QVERIFY(!QFileInfo::exists(dir.filePath("line.json")));
  }

  // Issue 16, item 2: a template made into the artist's template folder is one of their templates, listed in the
  // Template menu and chosen by name; a later drawing of that tree, which no bundled template has, chooses it.
  void anArtistsTemplateInTheirFolderIsListedAndChosenFromTheDrawing() {
    const Skeleton human = testing::LoadBundled("human");
    const io::ProjectKeyframe key = TailedRestPose(human);
    io::Project project;
    project.keyframes = {key};
    const QString own = QString::fromStdString(io::UserTemplateFolder());
    QVERIFY(own.startsWith(user_data_.path()));
    {
      MainWindow w(KEYSKETCH_TEMPLATE_DIR);
      Document* d = w.document();
      QVERIFY(d->Reset(project, QString()).ok());
      QVERIFY(QDir().mkpath(own));
      QVERIFY2(w.MakeTemplateFromKeyframe(own + "/lizard.json"), Std(w.lastError()).c_str());
      QCOMPARE(d->project().template_name, std::string("lizard"));
      QCOMPARE(d->project().template_file, std::string());  // by name, as a bundled template
      QVERIFY2(d->evaluation().keyframes[0].posed, d->evaluation().keyframes[0].problem.c_str());
      auto* entry = w.findChild<QAction*>("template-lizard");
      QVERIFY(entry);
      QVERIFY(entry->text().contains("yours"));
      QVERIFY(entry->isChecked());
    }
    // The app opened again: listed after the bundled ones, and the tailed drawing chooses it.
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    Document* d = w.document();
    QCOMPARE(d->templates().size(), d->bundled_count() + 1);
    QCOMPARE(d->templates().back().name, std::string("lizard"));
    QVERIFY(w.findChild<QAction*>("template-lizard"));
    QVERIFY(d->Edit("draw", [&](io::Project& p) {
      p.keyframes = {key};
      return true;
    }));
    QCOMPARE(d->project().template_name, std::string("lizard"));
    QVERIFY2(d->evaluation().keyframes[0].posed, d->evaluation().keyframes[0].problem.c_str());
    auto* label = w.findChild<QLabel*>("template-label");
    QVERIFY(label);
    QCOMPARE(label->text(), QString("Template: lizard (from the drawing)"));
    // Saved and opened again, the project finds it by its name.
    QTemporaryDir dir;
    QVERIFY(d->Save(dir.filePath("shot.keysketch")).ok());
    QVERIFY(d->Open(dir.filePath("shot.keysketch")).ok());
    QCOMPARE(d->skeleton().name, std::string("lizard"));
    // A project file that names another template (written by a script, or before the template was made) opens
    // on the one its drawings fit, as it follows them.
    io::Project elsewhere = project;
    elsewhere.template_name = "human";
    QVERIFY(io::WriteFileAtomically(Std(dir.filePath("elsewhere.keysketch")),
                                    io::ProjectToJson(elsewhere, testing::LoadBundled("human")))
                .ok());
    QVERIFY2(d->Open(dir.filePath("elsewhere.keysketch")).ok(), Std(w.lastError()).c_str());
    QCOMPARE(d->skeleton().name, std::string("lizard"));
    QVERIFY(d->evaluation().keyframes[0].posed);
    // A human drawing still gets `human`: the bundled templates are tried first.
    QVERIFY(d->Edit("draw", [&](io::Project& p) {
      p.keyframes = {DrawnRestPose(human, 400)};
      return true;
    }));
    QCOMPARE(d->project().template_name, std::string("human"));
    QVERIFY(QDir(own).removeRecursively());
  }

  // The character drawn again, its template made again under its name: the file is written over (the old one kept
  // as NAME.json1, as Blender keeps a .blend1), the project poses on the new lengths and keeps its undo history. A
  // bundled template's name, or another file's, is refused.
  void aTemplateMadeAgainReplacesItsFileAndKeepsTheOldOne() {
    const Skeleton human = testing::LoadBundled("human");
    io::Project project;
    project.keyframes = {TailedRestPose(human)};
    const QString own = QString::fromStdString(io::UserTemplateFolder());
    QVERIFY(QDir().mkpath(own));
    const QString path = own + "/gecko.json";
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    Document* d = w.document();
    QVERIFY(d->Reset(project, QString()).ok());
    QVERIFY2(w.MakeTemplateFromKeyframe(path), Std(w.lastError()).c_str());
    QCOMPARE(d->skeleton().name, std::string("gecko"));
    const auto tail_over_spine = [&] {
      const Skeleton& s = d->skeleton();
      return s.bones[s.FindBone("extra_1")].rest_length / s.bones[s.FindBone("spine")].rest_length;
    };
    const double tail_before = tail_over_spine();
    QFile first(path);
    QVERIFY(first.open(QIODevice::ReadOnly));
    const QByteArray first_text = first.readAll();
    first.close();

    // The tail drawn twice as long, as one undoable step.
    QVERIFY(d->Edit("longer tail", [&](io::Project& p) {
      auto& joints = p.keyframes[0].figure.joints_px;
      const Eigen::Vector2d pelvis = joints[human.FindJoint("pelvis")];
      joints.back() = pelvis + 2 * (joints.back() - pelvis);
      return true;
    }));
    const int steps = d->undo_stack()->count();
    QVERIFY2(w.MakeTemplateFromKeyframe(path), Std(w.lastError()).c_str());
    QCOMPARE(d->skeleton().name, std::string("gecko"));
    QVERIFY2(std::abs(tail_over_spine() / tail_before - 2) < 0.05, std::to_string(tail_over_spine()).c_str());
    QVERIFY2(d->evaluation().keyframes[0].posed, d->evaluation().keyframes[0].problem.c_str());
    QCOMPARE(d->templates().back().name, std::string("gecko"));  // the menu's copy is the new one too
    QCOMPARE(d->templates().back().bones[d->templates().back().FindBone("extra_1")].rest_length,
             d->skeleton().bones[d->skeleton().FindBone("extra_1")].rest_length);
    QFile kept(path + "1");
    QVERIFY(kept.open(QIODevice::ReadOnly));
    QCOMPARE(kept.readAll(), first_text);
    QVERIFY(QFileInfo::exists(own + "/gecko.prior.json1"));
    QVERIFY2(w.statusBar()->currentMessage().contains("kept as gecko.json1"),
             Std(w.statusBar()->currentMessage()).c_str());
    // Remaking adds no step: undo takes back the longer tail, posed on the template as it now is.
    QCOMPARE(d->undo_stack()->count(), steps);
    d->undo_stack()->undo();
    QCOMPARE(d->skeleton().name, std::string("gecko"));
    QVERIFY2(d->evaluation().keyframes[0].posed, d->evaluation().keyframes[0].problem.c_str());

    // Another file under that name, or a bundled template's name, is refused and writes nothing.
    QTemporaryDir elsewhere;
    QVERIFY(!w.MakeTemplateFromKeyframe(elsewhere.filePath("gecko.json")));
    QVERIFY2(w.lastError().contains("There is a template named gecko already in your template folder"),
             Std(w.lastError()).c_str());
    QVERIFY(!w.MakeTemplateFromKeyframe(elsewhere.filePath("human.json")));
    QVERIFY2(w.lastError().contains("human is one of KeySketch's own templates"), Std(w.lastError()).c_str());
    QVERIFY(QDir(elsewhere.path()).isEmpty());
    QVERIFY(QDir(own).removeRecursively());
  }

  // A template made outside the app while it is open (`keysketch template from-drawing` in a terminal) is listed
  // when the artist opens the Template menu, and a project whose drawings fit it moves onto it, one undo step.
  void aTemplateMadeWhileTheAppIsOpenIsFoundWhenTheArtistLooks() {
    const Skeleton human = testing::LoadBundled("human");
    const io::ProjectKeyframe key = TailedRestPose(human);
    io::Project project;
    project.keyframes = {key};
    const QString own = QString::fromStdString(io::UserTemplateFolder());
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    Document* d = w.document();
    QVERIFY(d->Reset(project, QString()).ok());
    QVERIFY(!d->evaluation().keyframes[0].posed);  // the tail fits no template yet
    auto* menu = w.findChild<QMenu*>("template-menu");
    QVERIFY(menu);
    emit menu->aboutToShow();
    QVERIFY(!d->ReloadTemplatesIfChanged());  // nothing changed: nothing read again
    // What the command line does: the template and its prior written into the artist's folder.
    Result<TemplateFromDrawing> made =
        MakeTemplateFromDrawing(key.figure, "rest.json", "lizard", KEYSKETCH_TEMPLATE_DIR);
    QVERIFY2(made, made ? "" : made.error().c_str());
    QVERIFY(QDir().mkpath(own));
    QVERIFY(io::WriteFileAtomically(Std(own + "/lizard.json"), made->template_text).ok());
    QVERIFY(io::WriteFileAtomically(Std(own + "/lizard.prior.json"), made->prior_text).ok());
    QVERIFY(!w.findChild<QAction*>("template-lizard"));
    const int steps = d->undo_stack()->count();
    emit menu->aboutToShow();
    QVERIFY(w.findChild<QAction*>("template-lizard"));
    QCOMPARE(d->templates().back().name, std::string("lizard"));
    QCOMPARE(d->project().template_name, std::string("lizard"));
    QVERIFY2(d->evaluation().keyframes[0].posed, d->evaluation().keyframes[0].problem.c_str());
    QCOMPARE(d->undo_stack()->count(), steps + 1);
    QVERIFY(!d->ReloadTemplatesIfChanged());
    d->undo_stack()->undo();
    QCOMPARE(d->project().template_name, std::string("human"));
    d->undo_stack()->redo();
    QCOMPARE(d->project().template_name, std::string("lizard"));
    // Removed outside the app, it leaves the menu; the open project keeps it, loaded, while its drawings fit no
    // other.
    QVERIFY(QDir(own).removeRecursively());
    QVERIFY(d->ReloadTemplatesIfChanged());
    QVERIFY(!w.findChild<QAction*>("template-lizard"));
    QCOMPARE(d->project().template_name, std::string("lizard"));
    QVERIFY(d->evaluation().keyframes[0].posed);
  }

  // The drawing rules people expect (issue 16), Qt-free: a circle is a head, a stroke from a bone's middle splits
  // it, a joint can be added on a bone and two merged.
  void strokesDrawAsPeopleDraw() {
    using P = Eigen::Vector2d;
    const StrokeOptions options;
    auto circle = [](P centre, double r, double start_deg = 90) {
      std::vector<P> points;
      for (int i = 0; i <= 36; ++i) {
        const double a = (start_deg + 10 * i) * M_PI / 180;
        points.push_back(centre + r * P(std::cos(a), std::sin(a)));
      }
      return points;
    };
    {  // Body line, then a head circle drawn on its top end: one joint at the centre, a bone to the neck.
      io::ProjectKeyframe k;
      QCOMPARE(AddStroke(&k, {{300, 150}, {300, 350}}, options), 1);
      QCOMPARE(AddStroke(&k, circle({300, 120}, 30), options), 1);
      QCOMPARE(static_cast<int>(k.figure.joints_px.size()), 3);
      QVERIFY((k.figure.joints_px[2] - P(300, 120)).norm() < 1.5);
      QVERIFY(k.figure.bones.back() == std::make_pair(0, 2));
      // A stroke out and back meets itself too, but is no circle.
      io::ProjectKeyframe back;
      QVERIFY(
          AddStroke(&back,
                    {{100, 100}, {200, 100}, {300, 100}, {200, 101}, {110, 101}, {101, 100}, {100, 101}, {100, 100}},
                    options) >= 1);
      QVERIFY(back.figure.joints_px.size() >= 2);
    }
    {  // The head first, then the body from below it: the body line joins the head's centre.
      io::ProjectKeyframe k;
      QCOMPARE(AddStroke(&k, circle({300, 120}, 30), options), 1);
      QCOMPARE(static_cast<int>(k.figure.joints_px.size()), 1);
      QVERIFY(k.figure.bones.empty());
      QCOMPARE(AddStroke(&k, {{300, 152}, {300, 350}}, options), 1);
      QCOMPARE(static_cast<int>(k.figure.joints_px.size()), 2);
      QVERIFY(k.figure.bones[0] == std::make_pair(0, 1));
    }
    {  // An arm from the middle of the body line splits it there: a neck joint.
      io::ProjectKeyframe k;
      QCOMPARE(AddStroke(&k, {{300, 100}, {300, 400}}, options), 1);
      QCOMPARE(AddStroke(&k, {{303, 160}, {380, 240}}, options), 1);
      QCOMPARE(static_cast<int>(k.figure.joints_px.size()), 4);
      QCOMPARE(static_cast<int>(k.figure.bones.size()), 3);
      QVERIFY((k.figure.joints_px[2] - P(300, 160)).norm() < 1e-9);
      QCOMPARE(k.bone_strokes, (std::vector<int>{0, 0, 1}));  // both halves are still the first stroke
      QVERIFY(ValidateFigure(k.figure, "t").ok());
      // A joint added on the arm, and merged away again.
      const int elbow = SplitBone(&k, 2, {340, 200});
      QCOMPARE(elbow, 4);
      QCOMPARE(static_cast<int>(k.figure.bones.size()), 4);
      QVERIFY(MergeJoints(&k, 3, elbow));
      QCOMPARE(static_cast<int>(k.figure.joints_px.size()), 4);
      QCOMPARE(static_cast<int>(k.figure.bones.size()), 3);
      QVERIFY(ValidateFigure(k.figure, "t").ok());
      QVERIFY(!MergeJoints(&k, 2, 2));
    }
  }

  // The stick figure people draw, drawn with the mouse in their order: a head circle, one line down to the hips,
  // both arms from the middle of that line, both legs from its end. It comes out as the 11 joints of `stick`,
  // posed.
  void aStickFigureDrawnHeadFirstWithTJunctionsIsPosed() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    using P = Eigen::Vector2d;
    std::vector<P> head;
    for (int i = 0; i <= 36; ++i) {
      const double a = (90 + 10 * i) * M_PI / 180;
      head.push_back(P(500, 200) + 40 * P(std::cos(a), std::sin(a)));
    }
    DrawStroke(w.canvas(), head);
    DrawStroke(w.canvas(), {P(500, 242), P(500, 480)});
    DrawStroke(w.canvas(), {P(500, 290), P(590, 380), P(620, 480)});
    DrawStroke(w.canvas(), {P(500, 290), P(410, 370), P(360, 300)});
    DrawStroke(w.canvas(), {P(500, 480), P(560, 640), P(570, 800)});
    DrawStroke(w.canvas(), {P(500, 480), P(440, 640), P(420, 800)});
    const io::ProjectKeyframe& drawn = w.document()->project().keyframes[0];
    QCOMPARE(static_cast<int>(drawn.figure.joints_px.size()), 11);
    QCOMPARE(w.document()->project().template_name, std::string("stick"));
    const KeyframeResult& result = w.document()->evaluation().keyframes[0];
    QVERIFY2(result.posed, result.problem.c_str());
    QCOMPARE(w.document()->skeleton().joint_names[result.labeling()[0]], std::string("head"));
    QDir().mkpath(APP_TEST_ARTEFACT_DIR);
    QVERIFY(w.grab().save(APP_TEST_ARTEFACT_DIR "/stick_figure_by_habit.png"));
  }

  // Keyframe › Turn around (T): the figure seen from behind, left and right swapped, in one undo step; the
  // keyframes after it, labeled closest to it, turn with it.
  void turnAroundSwapsLeftAndRightAndCarriesOn() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(ShowExample(w));
    Document* d = w.document();
    d->SetCurrent(0);
    QCOMPARE(d->current(), 0);
    const Skeleton& s = d->skeleton();
    const Labeling first = d->evaluation().keyframes[0].labeling();
    const Labeling second = d->evaluation().keyframes[1].labeling();
    QTest::keyClick(&w, Qt::Key_T);
    QCOMPARE(d->evaluation().keyframes[0].labeling(), TurnedAround(s, first));
    QVERIFY(d->evaluation().keyframes[0].posed);
    QCOMPARE(d->evaluation().keyframes[1].labeling(), TurnedAround(s, second));
    QCOMPARE(d->undo_stack()->undoText(), QString("Turn around"));
    d->undo_stack()->undo();
    QCOMPARE(d->evaluation().keyframes[0].labeling(), first);
  }

  // A scanned page of a stick figure imported into a new project: read for `stick` (after `human` fails to find
  // its 15 dots) and posed on it, the project moved to it.
  void aStickFigurePageImportsOntoTheStickTemplate() {
    const Skeleton stick = testing::LoadBundled("stick");
    const Figure figure = testing::HabitualStickFigureOnA4(stick);
    QTemporaryDir dir;
    const QString page = dir.filePath("stick.jpg");
    std::ofstream(Std(page), std::ios::binary) << testing::DrawPage({figure}, testing::PageStyle{}, 5).encoded;
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.SetBatch(true);
    QVERIFY(w.ImportImages({page}));
    QCOMPARE(w.document()->project().template_name, std::string("stick"));
    QCOMPARE(static_cast<int>(w.document()->project().keyframes.size()), 1);
    QVERIFY(w.document()->evaluation().keyframes[0].posed);
  }

  // A project whose page image is gone opens with its drawing, and says which image is missing.
  void aProjectWhosePageImageIsGoneSaysSo() {
    const Skeleton stick = testing::LoadBundled("stick");
    QTemporaryDir dir;
    const QString page = dir.filePath("stick.jpg");
    std::ofstream(Std(page), std::ios::binary)
        << testing::DrawPage({testing::HabitualStickFigureOnA4(stick)}, testing::PageStyle{}, 5).encoded;
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.SetBatch(true);
    QVERIFY(w.ImportImages({page}));
    // Saved into a folder of its own, away from the page and the working folder, the project still finds it.
    QVERIFY(QDir(dir.path()).mkpath("a/b"));
    const QString project = dir.filePath("a/b/p.keysketch");
    QVERIFY(w.SaveProject(project));
    Result<io::Project> on_disk = io::ReadProject(Std(project), KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(on_disk.ok());
    QCOMPARE(on_disk->keyframes[0].image, std::string("../../stick.jpg"));
    MainWindow whole(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(whole.OpenProject(project));
    QVERIFY2(whole.lastError().isEmpty(), qPrintable(whole.lastError()));
    QVERIFY(QFile::remove(page));
    QVERIFY(QDir().mkdir(page));  // a folder where the scan was
    MainWindow gone(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(gone.OpenProject(project));
    QVERIFY2(gone.lastError().contains("not there to trace over") &&
                 gone.lastError().contains("keyframe 1's ../../stick.jpg"),
             qPrintable(gone.lastError()));
    QCOMPARE(static_cast<int>(gone.document()->project().keyframes[0].figure.joints_px.size()), 11);
  }

  // The same drawn without dots: imported from its lines (docs/scanning.md, step 6) onto `stick`, and posed.
  void aStickFigureDrawnWithoutDotsImportsFromItsLines() {
    const Figure figure = testing::BentStickFigureOnA4(testing::LoadBundled("stick"));
    testing::PageStyle style;
    style.dot_radius_px = style.line_width_px / 2;
    QTemporaryDir dir;
    const QString page = dir.filePath("lines.jpg");
    std::ofstream(Std(page), std::ios::binary) << testing::DrawPage({figure}, style, 7).encoded;
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.SetBatch(true);
    QVERIFY(w.ImportImages({page}));
    QCOMPARE(w.document()->project().template_name, std::string("stick"));
    QCOMPARE(static_cast<int>(w.document()->project().keyframes.size()), 1);
    QCOMPARE(static_cast<int>(w.document()->project().keyframes[0].figure.joints_px.size()), 11);
    QVERIFY(w.document()->evaluation().keyframes[0].posed);
  }

  // A sheet of three figures whose middle one cannot be read (a forearm not drawn): it keeps its place as a
  // keyframe with no drawing, the page under it and the reason, so the third keeps its frame; saved and reopened,
  // the reason is still there.
  void aRefusedFigureOnASheetKeepsItsPlaceAndItsReason() {
    const Skeleton human = testing::LoadBundled("human");
    QTemporaryDir dir;
    const QString page =
        WriteSheetOfThree(human, dir, [](Figure* middle) { middle->bones.erase(middle->bones.begin() + 4); });
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.SetBatch(true);
    w.ImportImages({page});
    QVERIFY2(w.lastError().contains("figure 2 of 3"), qPrintable(w.lastError()));
    const io::Project& p = w.document()->project();
    QCOMPARE(static_cast<int>(p.keyframes.size()), 3);
    QCOMPARE(p.keyframes[2].frame - p.keyframes[1].frame, p.keyframes[1].frame - p.keyframes[0].frame);
    QVERIFY(p.keyframes[1].figure.joints_px.empty());
    QCOMPARE(p.keyframes[1].image, p.keyframes[0].image);
    const QString note = QString::fromStdString(p.keyframes[1].note);
    QVERIFY2(note.startsWith("Not read from sheet.jpg: figure 2 of 3 (x "), qPrintable(note));
    QVERIFY2(note.contains("2 pieces of ink"), qPrintable(note));
    const ShotResult& e = w.document()->evaluation();
    QVERIFY(e.keyframes[0].posed && e.keyframes[2].posed);
    QCOMPARE(e.keyframes[1].problem, p.keyframes[1].note);
    QVERIFY(p.keyframes[0].note.empty() && p.keyframes[2].note.empty());
    w.resize(1280, 800);
    w.show();
    w.document()->SetCurrent(1);
    QDir().mkpath(APP_TEST_ARTEFACT_DIR);
    QVERIFY(w.grab().save(APP_TEST_ARTEFACT_DIR "/refused_figure.png"));
    const QString saved = dir.filePath("sheet.keysketch");
    QVERIFY(w.document()->Save(saved).ok());
    MainWindow reopened(KEYSKETCH_TEMPLATE_DIR);
    reopened.SetBatch(true);
    QVERIFY(reopened.OpenProject(saved));
    QCOMPARE(reopened.document()->project().keyframes[1].note, p.keyframes[1].note);
    QCOMPARE(reopened.document()->evaluation().keyframes[1].problem, p.keyframes[1].note);
  }

  // A figure with the template's number of dots but not its tree (the left shin drawn from the right ankle) is
  // refused on its own, saying where it differs from the template; the sheet's other figures are read.
  void aFigureThatIsNotTheTemplatesTreeIsRefusedOnItsOwn() {
    const Skeleton human = testing::LoadBundled("human");
    const int l_knee = human.FindJoint("l_knee"), l_ankle = human.FindJoint("l_ankle"),
              r_ankle = human.FindJoint("r_ankle");
    QTemporaryDir dir;
    const QString page = WriteSheetOfThree(human, dir, [&](Figure* middle) {
      for (auto& bone : middle->bones) {
        if (bone == std::pair{l_knee, l_ankle} || bone == std::pair{l_ankle, l_knee}) bone = {r_ankle, l_ankle};
      }
    });
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.SetBatch(true);
    w.ImportImages({page});
    const io::Project& p = w.document()->project();
    QCOMPARE(static_cast<int>(p.keyframes.size()), 3);
    QVERIFY(p.keyframes[1].figure.joints_px.empty());
    const QString note = QString::fromStdString(p.keyframes[1].note);
    QVERIFY2(note.startsWith("Not read from sheet.jpg: figure 2 of 3 (x "), qPrintable(note));
    QVERIFY2(note.contains("template `human`'s"), qPrintable(note));
    const ShotResult& e = w.document()->evaluation();
    QVERIFY(e.keyframes[0].posed && e.keyframes[2].posed);
  }

  // Strokes drawn with the mouse make a figure that is labeled as the 3D pose it was projected from, and posed
  // as the core library poses that drawing.
  void drawingAFigureGivesALabeledPose() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.show();
    w.NewKeyframe();
    const Skeleton& human = w.document()->skeleton();
    // A random standing pose whose joints not joined by a bone are drawn at least 35 pixels apart (closer ones
    // would snap together, for an artist as for this test).
    std::mt19937 random(7);
    Figure truth;
    bool apart = false;
    for (int tries = 0; tries < 1000 && !apart; ++tries) {
      truth = testing::Draw(human, testing::RandomStandingHuman(human, &random, 0.35), 400, {500, 450});
      apart = true;
      for (int a = 0; a < human.joint_count(); ++a) {
        for (int b = a + 1; b < human.joint_count(); ++b) {
          const bool joined = std::any_of(human.bones.begin(), human.bones.end(), [&](const Bone& bone) {
            return std::minmax(bone.parent_joint, bone.child_joint) == std::minmax(a, b);
          });
          apart &= joined || (truth.joints_px[a] - truth.joints_px[b]).norm() >= 35;
        }
      }
    }
    QVERIFY(apart);
    // One stroke per bone, in the template's order: every stroke after the first starts on a joint drawn before
    // and must snap to it.
    for (const Bone& b : human.bones) {
      DrawStroke(w.canvas(), {truth.joints_px[b.parent_joint], truth.joints_px[b.child_joint]});
    }
    const io::ProjectKeyframe& drawn = w.document()->project().keyframes[0];
    QCOMPARE(static_cast<int>(drawn.figure.joints_px.size()), human.joint_count());
    QCOMPARE(static_cast<int>(drawn.figure.bones.size()), human.bone_count());
    const KeyframeResult& result = w.document()->evaluation().keyframes[0];
    QVERIFY2(result.posed, result.problem.c_str());
    // Each drawn joint carries the label of the template joint it was drawn at.
    for (size_t j = 0; j < drawn.figure.joints_px.size(); ++j) {
      int nearest = 0;
      for (int t = 1; t < human.joint_count(); ++t) {
        if ((truth.joints_px[t] - drawn.figure.joints_px[j]).norm() <
            (truth.joints_px[nearest] - drawn.figure.joints_px[j]).norm()) {
          nearest = t;
        }
      }
      QVERIFY((truth.joints_px[nearest] - drawn.figure.joints_px[j]).norm() < 3);  // the mouse is integer pixels
      QCOMPARE(human.joint_names[result.labeling()[j]], human.joint_names[nearest]);
    }
    QVERIFY(result.keyframe.search.best.within_limits);
    QCOMPARE(static_cast<int>(result.keyframe.search.flips.size()), human.bone_count());
    // The same pose as the core library gives the drawing directly.
    SequenceOptions options;  // the template's lengths, as a new project has
    Result<std::vector<Keyframe>> direct = ReconstructSequence(human, {drawn.figure}, {"direct"}, {}, options);
    QVERIFY(direct.ok());
    // (The app uses the learned prior; without it the ranking may differ, but the valid count may not.)
    QCOMPARE(result.keyframe.search.valid_count, (*direct)[0].search.valid_count);
    QVERIFY(w.suggestions()->count() > 0);
    QVERIFY(w.suggestions()->count() <= human.bone_count());
    QDir().mkpath(APP_TEST_ARTEFACT_DIR);
    QVERIFY(w.grab().save(APP_TEST_ARTEFACT_DIR "/drawn_figure.png"));
  }

  // A stroke's corners become joints; its ends snap to joints within the radius; a tap makes nothing; deleting a
  // stroke removes its bones and the joints left alone.
  void strokesMakeJointsAtCornersAndSnap() {
    io::ProjectKeyframe k;
    StrokeOptions options;
    // An arm bent at the elbow, drawn as one stroke of many points.
    std::vector<Eigen::Vector2d> arm;
    for (int i = 0; i <= 20; ++i) arm.emplace_back(100 + 5 * i, 100);            // shoulder → elbow, right
    for (int i = 1; i <= 20; ++i) arm.emplace_back(200 + 0.3 * i, 100 + 4 * i);  // elbow → wrist, down
    QCOMPARE(AddStroke(&k, arm, options), 2);
    QCOMPARE(static_cast<int>(k.figure.joints_px.size()), 3);
    QVERIFY((k.figure.joints_px[1] - Eigen::Vector2d(200, 100)).norm() < 1e-9);
    // A second stroke from near the shoulder snaps onto it.
    QCOMPARE(AddStroke(&k, {{104, 96}, {100, 20}}, options), 1);
    QCOMPARE(static_cast<int>(k.figure.joints_px.size()), 4);
    QCOMPARE(k.figure.bones.back().first, 0);
    QCOMPARE(AddStroke(&k, {{300, 300}, {302, 301}}, options), 0);  // a tap
    {  // Out from a joint to a corner and back onto it: one bone, not the same bone twice.
      io::ProjectKeyframe there;
      QCOMPARE(AddStroke(&there, {{100, 100}, {300, 100}}, options), 1);
      std::vector<Eigen::Vector2d> back;
      for (int i = 0; i <= 20; ++i) back.emplace_back(300, 100 + 10 * i);
      for (int i = 1; i <= 20; ++i) back.emplace_back(300 + 0.1 * i, 300 - 10 * i + 1);
      QCOMPARE(AddStroke(&there, back, options), 1);
      QCOMPARE(there.figure.bones.size(), size_t{2});
      io::Project project;
      project.keyframes = {there};
      const std::string text = io::ProjectToJson(project, testing::LoadBundled("human"));
      QVERIFY(io::ParseProject(text, "p", KEYSKETCH_TEMPLATE_DIR).ok());  // the file reader takes it
    }
    QCOMPARE(AddStroke(&k, {{101, 99}, {199, 101}}, options), 0);  // a bone already drawn
    QVERIFY(DeleteStroke(&k, 0));
    QCOMPARE(static_cast<int>(k.figure.joints_px.size()), 2);
    QCOMPARE(static_cast<int>(k.figure.bones.size()), 1);
    QVERIFY(!DeleteStroke(&k, 0));
  }

  // A tablet pen draws as the mouse does; its pressure is read.
  void tabletPenDrawsAStroke() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.NewKeyframe();
    CanvasWidget* canvas = w.canvas();
    const QPointF a = canvas->ToWidget({300, 300}), b = canvas->ToWidget({300, 600});
    auto pen = [&](QEvent::Type type, QPointF at, double pressure) {
      QTabletEvent event(type, QPointingDevice::primaryPointingDevice(), at, canvas->mapToGlobal(at), pressure, 0, 0, 0,
                         0, 0, Qt::NoModifier, type == QEvent::TabletRelease ? Qt::NoButton : Qt::LeftButton,
                         type == QEvent::TabletRelease ? Qt::NoButton : Qt::LeftButton);
      QApplication::sendEvent(canvas, &event);
    };
    pen(QEvent::TabletPress, a, 0.2);
    for (int i = 1; i <= 10; ++i) pen(QEvent::TabletMove, a + (b - a) * i / 10.0, 0.2 + 0.07 * i);
    pen(QEvent::TabletRelease, b, 0.0);
    const Figure& f = w.document()->project().keyframes[0].figure;
    QCOMPARE(static_cast<int>(f.bones.size()), 1);
    QVERIFY((f.joints_px[0] - Eigen::Vector2d(300, 300)).norm() < 2);
    QVERIFY((f.joints_px[1] - Eigen::Vector2d(300, 600)).norm() < 2);
  }

  // Keyframes are added by pasting a figure file and by dropping files on the window, reordered and deleted.
  void keyframesArePastedDroppedReorderedAndDeleted() {
    QTemporaryDir dir;
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    Document* d = w.document();
    Result<Figure> first = io::ReadFigure(KEYSKETCH_SOURCE_DIR "/examples/jumping-jacks/01.json");
    Result<Figure> third = io::ReadFigure(KEYSKETCH_SOURCE_DIR "/examples/jumping-jacks/03.json");
    QVERIFY(first.ok() && third.ok());
    QApplication::clipboard()->setText(QString::fromStdString(io::FigureToJson(*first)));
    QTest::keyClick(&w, Qt::Key_V, Qt::ControlModifier);
    QCOMPARE(d->project().keyframes.size(), size_t{1});
    QVERIFY(d->evaluation().keyframes[0].posed);
    QApplication::clipboard()->setText("not a figure");
    QTest::keyClick(&w, Qt::Key_V, Qt::ControlModifier);
    QCOMPARE(d->project().keyframes.size(), size_t{1});
    QVERIFY(w.lastError().startsWith("the clipboard:1:"));
    // Drop two figure files and a page image.
    QMimeData mime;
    mime.setUrls({QUrl::fromLocalFile(KEYSKETCH_SOURCE_DIR "/examples/jumping-jacks/02.json"),
                  QUrl::fromLocalFile(KEYSKETCH_SOURCE_DIR "/examples/jumping-jacks/03.json"),
                  QUrl::fromLocalFile(KEYSKETCH_SOURCE_DIR "/examples/scans/a4-ballpoint.jpg")});
    QDragEnterEvent enter(QPoint(100, 100), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w, &enter);
    QVERIFY(enter.isAccepted());
    QDropEvent drop(QPointF(100, 100), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w, &drop);
    QVERIFY(QTest::qWaitForWindowActive(&w));  // the import's progress dialog has closed
    QVERIFY2(d->project().keyframes.size() == 4, qPrintable(w.lastError()));
    QVERIFY(!d->project().keyframes[3].image.empty());  // the scan is kept under its figure
    QVERIFY(d->evaluation().keyframes[3].posed);
    for (size_t k = 1; k < 4; ++k) QVERIFY(d->project().keyframes[k].frame > d->project().keyframes[k - 1].frame);
    // Move keyframe 3 (the third figure) earlier: it trades places with keyframe 2; frames stay in order.
    d->SetCurrent(2);
    const std::vector<int> frames = {d->project().keyframes[0].frame, d->project().keyframes[1].frame,
                                     d->project().keyframes[2].frame};
    QTest::keyClick(&w, Qt::Key_BracketLeft, Qt::ControlModifier);
    QCOMPARE(d->current(), 1);
    QCOMPARE(d->project().keyframes[1].figure.joints_px, third->joints_px);
    for (int k = 0; k < 3; ++k) QCOMPARE(d->project().keyframes[k].frame, frames[k]);
    QTest::keyClick(&w, Qt::Key_Delete, Qt::ControlModifier | Qt::ShiftModifier);
    QCOMPARE(d->project().keyframes.size(), size_t{3});
    QVERIFY(d->project().keyframes[1].figure.joints_px != third->joints_px);
  }

  // A click on a thumbnail adopts exactly the pose it shows: the clicked bone turns through the picture plane and
  // is pinned there; no other pin changes.
  void clickingAThumbnailFlipsExactlyThatBone() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.show();
    QVERIFY(w.OpenProject(kExample));
    w.document()->SetCurrent(2);
    SuggestionStrip* strip = w.suggestions();
    QVERIFY(strip->count() > 0);
    const Skeleton& human = w.document()->skeleton();
    for (int i : {0, 5, strip->count() - 1}) {
      const KeyframeResult* result = &w.document()->evaluation().keyframes[2];
      const std::vector<Eigen::Vector3d> before =
          BoneVectors(result->keyframe.reconstruction, human, result->keyframe.search.best.signs);
      const BonePins pins_before = w.document()->project().keyframes[2].pins;
      const int bone = strip->BoneOf(i);
      const std::vector<Eigen::Vector3d> shown = strip->JointsOf(i);
      QTest::mouseClick(strip, Qt::LeftButton, Qt::NoModifier, strip->ThumbnailRect(i).center());
      result = &w.document()->evaluation().keyframes[2];
      const std::vector<Eigen::Vector3d> after =
          BoneVectors(result->keyframe.reconstruction, human, result->keyframe.search.best.signs);
      QVERIFY(std::abs(before[bone].z()) > 1e-9);
      QVERIFY((after[bone] - Eigen::Vector3d(before[bone].x(), before[bone].y(), -before[bone].z())).norm() < 1e-9);
      const std::vector<Eigen::Vector3d> now = result->chosen;
      for (size_t j = 0; j < now.size(); ++j) QVERIFY((now[j] - shown[j]).norm() < 1e-9);
      const BonePins& pins = w.document()->project().keyframes[2].pins;
      for (int b = 0; b < human.bone_count(); ++b) {
        if (b == bone) {
          QCOMPARE(pins[b], result->keyframe.search.best.signs[b] ? Pin::kToward : Pin::kAway);
        } else {
          QCOMPARE(pins[b], pins_before.empty() ? Pin::kFree : pins_before[b]);
        }
      }
      QVERIFY(strip->count() > 0);  // redrawn for the new pose
      QVERIFY(strip->count() <= human.bone_count());
    }
    // A click re-ranks only from its keyframe on; a full evaluation of the same project agrees exactly.
    auto fresh = Shot::Create("human", KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(fresh.ok());
    const ShotResult& full = (*fresh)->Update(w.document()->project());
    const ShotResult& incremental = w.document()->evaluation();
    for (size_t k = 0; k < full.keyframes.size(); ++k) {
      QCOMPARE(incremental.keyframes[k].keyframe.search.best.signs, full.keyframes[k].keyframe.search.best.signs);
      QCOMPARE(incremental.keyframes[k].keyframe.search.valid_count, full.keyframes[k].keyframe.search.valid_count);
      for (size_t j = 0; j < full.keyframes[k].optimized.size(); ++j) {
        QVERIFY((incremental.keyframes[k].optimized[j] - full.keyframes[k].optimized[j]).norm() < 1e-9);
      }
    }
  }

  // A right-click near a joint moves to the labeling NextLabelingNear names: that joint's label changes.
  void rightClickCyclesTheLabeling() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.show();
    QVERIFY(w.OpenProject(kExample));
    Document* d = w.document();
    const KeyframeResult& before = d->evaluation().keyframes[0];
    const Labeling old_labeling = before.labeling();
    const int wrist = static_cast<int>(
        std::find(old_labeling.begin(), old_labeling.end(), d->skeleton().FindJoint("l_wrist")) - old_labeling.begin());
    w.canvas()->repaint();
    const QPoint at = w.canvas()->ToWidget(d->project().keyframes[0].figure.joints_px[wrist]).toPoint();
    QTest::mouseClick(w.canvas(), Qt::RightButton, Qt::NoModifier, at);
    const KeyframeResult& after = d->evaluation().keyframes[0];
    QVERIFY(after.posed);
    QVERIFY(after.labeling()[wrist] != old_labeling[wrist]);
    QCOMPARE(d->skeleton().joint_names[after.labeling()[wrist]], std::string("r_wrist"));
    QVERIFY(d->project().keyframes[0].labeling.has_value());
    // Once more swaps it back.
    QTest::mouseClick(w.canvas(), Qt::RightButton, Qt::NoModifier, at);
    QCOMPARE(d->evaluation().keyframes[0].labeling()[wrist], old_labeling[wrist]);
  }

  // Undo brings back every earlier state, redo every later one.
  void undoAndRedo() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.OpenProject(kExample));
    Document* d = w.document();
    std::vector<std::string> states = {ProjectText(d)};
    w.AdoptFlip(3);
    states.push_back(ProjectText(d));
    w.canvas()->SetTool(CanvasWidget::Tool::kErase);
    w.canvas()->repaint();
    const Figure& f = d->project().keyframes[0].figure;
    const QPointF mid =
        (w.canvas()->ToWidget(f.joints_px[f.bones[2].first]) + w.canvas()->ToWidget(f.joints_px[f.bones[2].second])) /
        2;
    QTest::mouseClick(w.canvas(), Qt::LeftButton, Qt::NoModifier, mid.toPoint());
    QCOMPARE(d->project().keyframes[0].figure.bones.size(), f.bones.size());  // f is the new figure now
    states.push_back(ProjectText(d));
    QVERIFY(states[2] != states[1]);
    QVERIFY(!d->evaluation().keyframes[0].posed);  // 14 joints now
    w.squash_slider()->setValue(80);
    states.push_back(ProjectText(d));
    QCOMPARE(d->project().squashiness, 0.8);
    for (int i = static_cast<int>(states.size()) - 2; i >= 0; --i) {
      QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
      QCOMPARE(ProjectText(d), states[i]);
    }
    for (size_t i = 1; i < states.size(); ++i) {
      QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
      QCOMPARE(ProjectText(d), states[i]);
    }
    QVERIFY(!d->evaluation().keyframes[0].posed);
  }

  // Save, then open: the same document, and it evaluates to the same poses.
  void saveThenOpenGivesTheSameDocument() {
    QTemporaryDir dir;
    MainWindow a(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(a.OpenProject(kExample));
    a.AdoptFlip(4);
    a.squash_slider()->setValue(55);
    QVERIFY(a.document()->modified());
    const QString path = dir.filePath("jj.keysketch");
    QVERIFY(a.SaveProject(path));
    QVERIFY(!a.document()->modified());
    MainWindow b(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(b.OpenProject(path));
    QCOMPARE(ProjectText(b.document()), ProjectText(a.document()));
    for (size_t k = 0; k < a.document()->evaluation().keyframes.size(); ++k) {
      QCOMPARE(b.document()->evaluation().keyframes[k].keyframe.search.best.signs,
               a.document()->evaluation().keyframes[k].keyframe.search.best.signs);
    }
    // A bad project is refused with one line naming the file, and the open document is kept.
    const QString bad = dir.filePath("bad.keysketch");
    std::ofstream(bad.toStdString()) << R"({"keysketch_project": 1, "template": "human", "keyframes": [{"frame": 0}]})";
    QVERIFY(!b.OpenProject(bad));
    QVERIFY(b.lastError().startsWith(bad + ": /keyframes/0"));
    QVERIFY(!b.lastError().contains('\n'));
    QCOMPARE(ProjectText(b.document()), ProjectText(a.document()));
  }

  // Killing the app in the middle of saving leaves the old or the new file, whole. A child process saves two
  // large projects in turn as fast as it can and is killed with SIGKILL at random moments.
  void killedDuringSaveLeavesOldOrNew() {
    QTemporaryDir dir;
    Document a(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(a.Open(kExample).ok());
    io::Project big = a.project();
    big.optimize = false;  // the child saves; evaluating is not what is tested
    while (big.keyframes.size() < 3000) {
      io::ProjectKeyframe k = big.keyframes[big.keyframes.size() % 8];
      k.frame = big.keyframes.back().frame + 1;
      big.keyframes.push_back(k);
    }
    io::Project other = big;
    other.squashiness = 0.9;
    const std::string text_a = io::ProjectToJson(big, a.skeleton()), text_b = io::ProjectToJson(other, a.skeleton());
    const QString path = dir.filePath("big.keysketch");
    Document b(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(a.Reset(big, path).ok());
    QVERIFY(b.Reset(other, path).ok());
    QVERIFY(a.Save(path).ok());
    std::mt19937 random(1);
    // A save's temporary is a new ".big.keysketch.XXXXXX" each time (io::WriteFileAtomically).
    auto temporaries = [&] {
      return QDir(dir.path()).entryList({".big.keysketch.*"}, QDir::Files | QDir::Hidden | QDir::System);
    };
    int killed_mid_write = 0;
    int trials = 0;
    for (; trials < 400 && killed_mid_write < 5; ++trials) {
      const pid_t child = fork();
      if (child == 0) {
        for (;;) {
          (void)a.Save(path);
          (void)b.Save(path);
        }
      }
      if (trials % 2) {
        usleep(std::uniform_int_distribution<int>(2000, 60000)(random));  // anywhere in the save cycle
      } else {
        QElapsedTimer waited;  // inside the write: as soon as the temporary file appears
        waited.start();
        while (temporaries().isEmpty() && waited.elapsed() < 5000) {
        }
        usleep(std::uniform_int_distribution<int>(0, 800)(random));
      }
      kill(child, SIGKILL);
      waitpid(child, nullptr, 0);
      const QStringList left = temporaries();
      if (!left.isEmpty()) ++killed_mid_write;  // killed between writing and renaming
      for (const QString& name : left) QFile::remove(dir.filePath(name));
      std::ifstream in(path.toStdString(), std::ios::binary);
      const std::string on_disk((std::istreambuf_iterator<char>(in)), {});
      QVERIFY2(on_disk == text_a || on_disk == text_b, "the project file is neither the old nor the new one");
    }
    qInfo("killed %d times, %d of them between writing and renaming", trials, killed_mid_write);
    QVERIFY(killed_mid_write > 0);  // the kills did land inside saves
  }

  // Autosaved work comes back after a crash, as unsaved work, when its project is opened again; each project and
  // each unsaved window has its own autosave, and only work that was offered is ever removed.
  void autosaveRecoversWork() {
    QDir(MainWindow::AutosaveFolder()).removeRecursively();
    QTemporaryDir dir;
    const QString project = dir.filePath("jj.keysketch"), other = dir.filePath("other.keysketch");
    QVERIFY(QFile::copy(kExample, project) && QFile::copy(kExample, other));
    std::string expected;
    QString lost;
    {
      MainWindow w(KEYSKETCH_TEMPLATE_DIR);
      QVERIFY(w.OpenProject(project));
      w.AdoptFlip(6);
      w.WriteAutosave();
      expected = ProjectText(w.document());
      lost = w.autosave().owned();
      QVERIFY(QFile::exists(lost));
      // No clean close: the window is destroyed as a crash would leave things (the autosave stays).
    }
    {  // Another project opened and closed normally: not offered that work, and does not delete it.
      MainWindow w(KEYSKETCH_TEMPLATE_DIR);
      w.SetRecoveryPrompt([](const QString&) -> MainWindow::Recovery { qFatal("offered another project's work"); });
      QVERIFY(w.OpenProject(other));
      w.AdoptFlip(3);
      w.WriteAutosave();
      QVERIFY(w.autosave().owned() != lost);
      QVERIFY(w.close());
      QVERIFY(!QFile::exists(w.autosave().owned()));
    }
    QVERIFY(QFile::exists(lost));
    {  // Nobody to ask (batch): the work stays for later.
      MainWindow w(KEYSKETCH_TEMPLATE_DIR);
      w.SetBatch(true);
      QVERIFY(w.OpenProject(project));
      QVERIFY(!w.document()->modified());
    }
    QVERIFY(QFile::exists(lost));
    {  // Nobody asked in a window that then edits, autosaves and closes: the lost work is neither written over nor
       // removed.
      MainWindow w(KEYSKETCH_TEMPLATE_DIR);
      w.SetRecoveryPrompt([](const QString&) { return MainWindow::Recovery::kNotAsked; });
      QVERIFY(w.OpenProject(project));
      w.AdoptFlip(4);
      w.WriteAutosave();
      QVERIFY(w.autosave().owned() != lost);
      QVERIFY(w.close());
    }
    QVERIFY(QFile::exists(lost));
    QFile kept(lost);
    QVERIFY(kept.open(QIODevice::ReadOnly));
    QCOMPARE(kept.readAll().toStdString(), expected);  // the lost work, byte for byte
    {                                                  // Opening the project again offers it.
      MainWindow w(KEYSKETCH_TEMPLATE_DIR);
      QString asked;
      w.SetRecoveryPrompt([&](const QString& question) {
        asked = question;
        return MainWindow::Recovery::kRecover;
      });
      QVERIFY(w.OpenProject(project));
      QVERIFY2(asked.contains("jj.keysketch"), qPrintable(asked));
      QCOMPARE(ProjectText(w.document()), expected);
      QVERIFY(w.document()->modified());
      QCOMPARE(w.document()->path(), project);
      // While this window holds it, a second window on the same project writes its own.
      MainWindow second(KEYSKETCH_TEMPLATE_DIR);
      second.SetRecoveryPrompt([](const QString&) -> MainWindow::Recovery { qFatal("offered a held autosave"); });
      QVERIFY(second.OpenProject(project));
      second.AdoptFlip(2);
      second.WriteAutosave();
      QVERIFY(second.autosave().owned() != w.autosave().owned());
      QVERIFY(w.SaveProject(project));  // saved: nothing left to recover
      QVERIFY(!QFile::exists(lost));
      QVERIFY(second.close());
    }
    {  // Unsaved work of a window that crashed is offered at the next start; declined, it is removed.
      QString untitled;
      {
        MainWindow w(KEYSKETCH_TEMPLATE_DIR);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        Result<Figure> figure = io::ReadFigure(KEYSKETCH_SOURCE_DIR "/examples/jumping-jacks/01.json");
        QVERIFY(figure.ok());
        QApplication::clipboard()->setText(QString::fromStdString(io::FigureToJson(*figure)));
        QTest::keyClick(&w, Qt::Key_V, Qt::ControlModifier);
        QCOMPARE(w.document()->project().keyframes.size(), size_t{1});
        w.WriteAutosave();
        untitled = w.autosave().owned();
        QVERIFY(QFile::exists(untitled));
        expected = ProjectText(w.document());
      }
      MainWindow w(KEYSKETCH_TEMPLATE_DIR);
      w.SetRecoveryPrompt([](const QString&) { return MainWindow::Recovery::kRecover; });
      QVERIFY(w.RecoverAutosave());
      QCOMPARE(ProjectText(w.document()), expected);
      QVERIFY(w.document()->path().isEmpty());
      QCOMPARE(w.autosave().owned(), untitled);  // adopted: written again there, removed at a clean close
      QVERIFY(w.close());
      QVERIFY(!QFile::exists(untitled));
    }
    QDir(MainWindow::AutosaveFolder()).removeRecursively();
  }

  // Deleting keyframes in any order, the last one among them, never takes the app down; undo brings them back.
  void deletingKeyframesInAnyOrder() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.OpenProject(kExample));
    Document* d = w.document();
    const std::string start = ProjectText(d);
    const int count = static_cast<int>(d->project().keyframes.size());
    std::mt19937 random(3);
    for (int order = 0; order < 4; ++order) {
      for (int left = count; left > 0; --left) {
        // The last keyframe first, then the first, then at random.
        d->SetCurrent(order == 0 ? left - 1 : order == 1 ? 0 : static_cast<int>(random() % left));
        const int at = d->current();
        w.SetFrame(d->project().keyframes[at].frame);
        QTest::keyClick(&w, Qt::Key_Delete, Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(static_cast<int>(d->project().keyframes.size()), left - 1);
        QCOMPARE(d->current(), left == 1 ? -1 : std::min(at, left - 2));  // the next one, or the new last
        w.grab();                                                         // every view paints the state left
      }
      QCOMPARE(d->current(), -1);
      for (int k = 0; k < count; ++k) d->undo_stack()->undo();
      QCOMPARE(ProjectText(d), start);
      w.grab();
    }
  }

  // Playing or scrubbing, every frame shows a pose: the keys' own, and between them the in-between, which lies
  // among its keys and fills a good part of the view.
  void everyFrameShowsAPose() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(ShowExample(w));
    const io::Project& p = w.document()->project();
    const ShotResult& e = w.document()->evaluation();
    const int joints = w.document()->skeleton().joint_count();
    for (int f = p.keyframes.front().frame; f <= p.keyframes.back().frame; ++f) {
      w.SetFrame(f);
      const std::vector<Eigen::Vector3d>& shown = w.front_view()->joints();
      QCOMPARE(static_cast<int>(shown.size()), joints);
      size_t before = 0;
      while (before + 1 < p.keyframes.size() && p.keyframes[before + 1].frame <= f) ++before;
      const size_t after = std::min(before + 1, p.keyframes.size() - 1);
      if (p.keyframes[before].frame == f) {
        for (int j = 0; j < joints; ++j) QVERIFY((shown[j] - e.keyframes[before].optimized[j]).norm() < 1e-6);
        continue;
      }
      // Between the keys: within their joints' box, grown by a tenth of the figure's height.
      Eigen::Vector3d lo = e.keyframes[before].optimized[0], hi = lo;
      for (size_t k : {before, after}) {
        for (const Eigen::Vector3d& q : e.keyframes[k].optimized) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
      }
      const double margin = 0.1 * (hi.y() - lo.y());
      for (const Eigen::Vector3d& q : shown) {
        QVERIFY2((q.array() >= lo.array() - margin).all() && (q.array() <= hi.array() + margin).all(),
                 qPrintable(QString("frame %1: a joint outside its keys").arg(f)));
      }
    }
    // Frame 5 of the example, as the artist sees it: bright bones over the dark view, not an empty view.
    w.SetFrame(5);
    const QImage view = w.front_view()->grab().toImage();
    int bright = 0;
    for (int y = 0; y < view.height(); ++y) {
      for (int x = 0; x < view.width(); ++x) bright += qGray(view.pixel(x, y)) > 120;
    }
    QVERIFY2(bright > view.width() * view.height() / 200, qPrintable(QString("%1 bright pixels").arg(bright)));
  }

  // At 1280 × 800 and 1920 × 1080 every panel is on screen with room to use it; the layout the user leaves is
  // the one the next start shows.
  void everyPanelFitsTheScreen() {
    QSettings().remove("window");
    QDir().mkpath(APP_TEST_ARTEFACT_DIR);
    for (const QSize size : {QSize(1280, 800), QSize(1920, 1080)}) {
      MainWindow w(KEYSKETCH_TEMPLATE_DIR);
      w.resize(size);
      w.show();
      QVERIFY(QTest::qWaitForWindowExposed(&w));
      QVERIFY(w.OpenProject(kExample));
      QApplication::processEvents();
      QCOMPARE(w.size(), size);
      const QRect window = w.rect();
      const std::vector<std::pair<const char*, QWidget*>> panels = {{"canvas", w.canvas()},
                                                                    {"drawn view", w.front_view()},
                                                                    {"orbit view", w.orbit_view()},
                                                                    {"suggestions", w.suggestions()->parentWidget()},
                                                                    {"squashiness", w.squash_slider()},
                                                                    {"timeline", w.timeline()},
                                                                    {"keyframes", w.keyframe_strip()}};
      for (const auto& [name, panel] : panels) {
        const QRect at(panel->mapTo(&w, QPoint(0, 0)), panel->size());
        QVERIFY2(panel->isVisible() && window.contains(at) && at.width() >= 100 && at.height() >= 12,
                 qPrintable(QString("%1 at %2x%3: %4,%5 %6x%7")
                                .arg(name)
                                .arg(size.width())
                                .arg(size.height())
                                .arg(at.x())
                                .arg(at.y())
                                .arg(at.width())
                                .arg(at.height())));
      }
      QVERIFY(w.grab().save(QString(APP_TEST_ARTEFACT_DIR "/window-%1x%2.png").arg(size.width()).arg(size.height())));
    }
    // A layout that fits the screen comes back as it was; one saved on a larger screen is brought within this one.
    const QRect screen = QGuiApplication::primaryScreen()->availableGeometry();
    for (const bool larger : {false, true}) {
      QSize size;
      QList<int> sides;
      {
        MainWindow w(KEYSKETCH_TEMPLATE_DIR);
        size = larger ? screen.size() + QSize(400, 300)
                      : (screen.size() - QSize(120, 120)).expandedTo(w.minimumSizeHint());
        w.resize(size);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        w.SaveLayout();
      }
      MainWindow again(KEYSKETCH_TEMPLATE_DIR);
      again.RestoreLayout();
      if (larger) {
        QVERIFY2(again.width() <= screen.width() && again.height() <= screen.height(),
                 qPrintable(QString("%1x%2 on a %3x%4 screen")
                                .arg(again.width())
                                .arg(again.height())
                                .arg(screen.width())
                                .arg(screen.height())));
      } else {
        QCOMPARE(again.size(), size);
      }
    }
    QSettings().remove("window");
  }

  // A figure that does not fit the template says where, in words, and marks the places on the canvas.
  void aFigureThatDoesNotFitSaysWhere() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    // The stick figure people draw, arms from the neck and both legs from one hip point, in a project whose
    // artist chose `human` (left to follow the drawing, it would move to `stick`).
    w.findChild<QAction*>("template-human")->trigger();
    Figure f;
    f.joints_px = {{500, 100}, {500, 180}, {500, 400}, {430, 260}, {570, 260}, {400, 340},
                   {600, 340}, {460, 520}, {540, 520}, {450, 650}, {550, 650}};
    f.bones = {{1, 0}, {1, 2}, {1, 3}, {3, 5}, {1, 4}, {4, 6}, {2, 7}, {7, 9}, {2, 8}, {8, 10}};
    QApplication::clipboard()->setText(QString::fromStdString(io::FigureToJson(f)));
    QTest::keyClick(&w, Qt::Key_V, Qt::ControlModifier);
    const KeyframeResult& r = w.document()->evaluation().keyframes.at(0);
    QVERIFY(!r.posed);
    QCOMPARE(r.differences.size(), size_t{2});
    QVERIFY2(QString::fromStdString(r.problem).contains("have 2 joints each; template `human`'s have 3"),
             r.problem.c_str());
    QVERIFY(r.problem.find('/') == std::string::npos);
    const QImage canvas = w.canvas()->grab().toImage();
    int orange = 0;
    for (int y = 0; y < canvas.height(); ++y) {
      for (int x = 0; x < canvas.width(); ++x) {
        const QColor c = canvas.pixelColor(x, y);
        orange += c.red() > 200 && c.green() > 90 && c.green() < 170 && c.blue() < 90;
      }
    }
    QVERIFY2(orange > 500, qPrintable(QString("%1 orange pixels").arg(orange)));
    QDir().mkpath(APP_TEST_ARTEFACT_DIR);
    canvas.save(APP_TEST_ARTEFACT_DIR "/figure-differences.png");
  }

  // Figure files imported or a figure pasted beyond what a project holds are refused, with the limit said, and
  // the project is as it was (it could not be saved otherwise).
  void importingMoreFiguresThanAProjectHoldsIsRefused() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.SetBatch(true);
    const QString figure = QStringLiteral(KEYSKETCH_SOURCE_DIR "/examples/jumping-jacks/01.json");
    QVERIFY(w.ImportFigures({figure, figure}));
    QCOMPARE(static_cast<int>(w.document()->project().keyframes.size()), 2);
    QStringList many;
    for (int i = 0; i < io::kMaxProjectKeyframes - 1; ++i) many << figure;
    QVERIFY(!w.ImportFigures(many));
    QVERIFY2(w.lastError().contains("at most 10000 keyframes"), qPrintable(w.lastError()));
    QCOMPARE(static_cast<int>(w.document()->project().keyframes.size()), 2);
    // A project at the limit (keyframes a scan refused, which cost nothing to evaluate) takes no pasted figure.
    io::Project full;
    for (int k = 0; k < io::kMaxProjectKeyframes; ++k) {
      io::ProjectKeyframe& key = full.keyframes.emplace_back();
      key.frame = k;
      key.note = "not read";
    }
    QTemporaryDir dir;
    const QString path = dir.filePath("full.keysketch");
    std::ofstream(Std(path)) << io::ProjectToJson(full, testing::LoadBundled("human"));
    MainWindow v(KEYSKETCH_TEMPLATE_DIR);
    v.SetBatch(true);
    QVERIFY(v.OpenProject(path));
    QVERIFY(v.lastError().isEmpty());
    v.show();  // the shortcut goes to a window on screen
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    QFile drawn(figure);
    QVERIFY(drawn.open(QIODevice::ReadOnly));
    QApplication::clipboard()->setText(QString::fromUtf8(drawn.readAll()));
    QTest::keyClick(&v, Qt::Key_V, Qt::ControlModifier);
    QVERIFY2(v.lastError().contains("at most 10000 keyframes"), qPrintable(v.lastError()));
    QCOMPARE(static_cast<int>(v.document()->project().keyframes.size()), io::kMaxProjectKeyframes);
  }

  // A project whose keyframe names a pipe as its image opens and paints without waiting on the pipe.
  void aPipeAsAKeyframeImageDoesNotHang() {
    QTemporaryDir dir;
    const QString fifo = dir.filePath("page.png");
    QVERIFY(::mkfifo(fifo.toLocal8Bit().constData(), 0600) == 0);
    Result<io::Project> project = io::ReadProject(Std(kExample), KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(project.ok());
    project->keyframes[0].image = "page.png";
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const Skeleton human = testing::LoadBundled("human");
    QVERIFY(io::WriteFileAtomically(Std(dir.filePath("pipe.keysketch")), io::ProjectToJson(*project, human)).ok());
    QVERIFY(w.OpenProject(dir.filePath("pipe.keysketch")));
    QElapsedTimer timer;
    timer.start();
    w.canvas()->repaint();  // reads the image
    QVERIFY(timer.elapsed() < 5000);
    QCOMPARE(w.document()->project().keyframes[0].image, Std(dir.filePath("page.png")));
  }

  // The largest page an import reads is a setting: a page over it is refused before it is decoded, in words.
  void theLargestPageIsASetting() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    QSettings().setValue("scan/max_megapixels", 1);
    QVERIFY(!w.ImportImages({KEYSKETCH_SOURCE_DIR "/examples/scans/a4-ballpoint.jpg"}));
    QCOMPARE(w.document()->project().keyframes.size(), size_t{0});
    QVERIFY2(w.lastError().contains("a4-ballpoint.jpg") && w.lastError().contains("1000000"),
             qPrintable(w.lastError()));
    QSettings().remove("scan/max_megapixels");
    w.ImportImages({KEYSKETCH_SOURCE_DIR "/examples/scans/a4-ballpoint.jpg"});
    QCOMPARE(w.document()->project().keyframes.size(), size_t{1});
  }

  // A photo taken at an angle is shown flattened, as the figure was read from it, and the view frames the figure.
  void importedPhotoIsShownFlattened() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.ImportImages({KEYSKETCH_SOURCE_DIR "/examples/scans/tilted-photo.jpg"});  // warns of the photo's dark border
    QVERIFY2(w.document()->project().keyframes.size() == 1, qPrintable(w.lastError()));
    const io::ProjectKeyframe& k = w.document()->project().keyframes.at(0);
    QCOMPARE(k.image_corners.size(), size_t{4});
    const QImage photo(KEYSKETCH_SOURCE_DIR "/examples/scans/tilted-photo.jpg");
    for (const Eigen::Vector2d& c : k.image_corners) {
      QVERIFY(c.x() >= 0 && c.y() >= 0 && c.x() <= photo.width() && c.y() <= photo.height());
    }
    for (const Eigen::Vector2d& j : k.figure.joints_px) {
      QVERIFY(j.x() >= 0 && j.y() >= 0 && j.x() <= k.image_page_size.x() && j.y() <= k.image_page_size.y());
    }
    QVERIFY(w.canvas()->zoom() > 1);  // framed on the figure, not the whole photo
    QDir().mkpath(APP_TEST_ARTEFACT_DIR);
    QVERIFY(w.canvas()->grab().save(APP_TEST_ARTEFACT_DIR "/tilted-photo-canvas.png"));
  }

  // A figure framed before the window took its size (a page imported from the command line, before show) is
  // framed in the window as shown: centred, filling it within the margin; after a zoom the user's view stays.
  void theFigureIsFramedInTheWindowAsShown() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.SetBatch(true);
    w.ImportImages({KEYSKETCH_SOURCE_DIR "/examples/scans/a4-ballpoint.jpg"});  // framed while hidden
    QCOMPARE(w.document()->project().keyframes.size(), size_t{1});
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QApplication::processEvents();
    CanvasWidget* canvas = w.canvas();
    auto figure_box = [&] {
      QRectF box;
      for (const Eigen::Vector2d& j : w.document()->project().keyframes[0].figure.joints_px) {
        box = box.united(QRectF(canvas->ToWidget(j), QSizeF(1e-6, 1e-6)));
      }
      return box;
    };
    const QRectF shown = figure_box();
    const QPointF middle = QRectF(canvas->rect()).center();
    QVERIFY2((shown.center() - middle).manhattanLength() < 2,
             qPrintable(QString("figure centred at %1,%2, canvas centre %3,%4")
                            .arg(shown.center().x())
                            .arg(shown.center().y())
                            .arg(middle.x())
                            .arg(middle.y())));
    const double fill = std::max(shown.width() / (canvas->width() - 80), shown.height() / (canvas->height() - 80));
    QVERIFY2(std::abs(fill - 1) < 0.01, qPrintable(QString("the figure fills %1 of the view").arg(fill)));
    // Zoomed by the user, a resize keeps the zoom.
    canvas->ZoomAbout(middle, 0.5);
    const double zoom = canvas->zoom();
    w.resize(1400, 900);
    QApplication::processEvents();
    QCOMPARE(canvas->zoom(), zoom);
  }

  // Labels where joints are drawn close (a stick figure's shoulders and hips at the neck and pelvis) do not cover
  // one another: every pair of the boxes drawn is apart, on a figure drawn small.
  void labelsOfCloseJointsDoNotOverlap() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(ShowExample(w));
    for (int k = 0; k < static_cast<int>(w.document()->project().keyframes.size()); ++k) {
      w.document()->SetCurrent(k);
      w.canvas()->ResetView();
      w.canvas()->ZoomAbout(QRectF(w.canvas()->rect()).center(), 0.4);
      w.canvas()->repaint();
      const std::vector<QRectF>& boxes = w.canvas()->label_boxes();
      QCOMPARE(boxes.size(), w.document()->project().keyframes[k].figure.joints_px.size());
      for (size_t i = 0; i < boxes.size(); ++i) {
        for (size_t j = 0; j < i; ++j) {
          QVERIFY2(!boxes[i].intersects(boxes[j]),
                   qPrintable(QString("keyframe %1: labels %2 and %3 overlap").arg(k + 1).arg(i).arg(j)));
        }
      }
      if (k == 1) {
        QDir().mkpath(APP_TEST_ARTEFACT_DIR);
        QVERIFY(w.canvas()->grab().save(APP_TEST_ARTEFACT_DIR "/labels-small.png"));
      }
    }
  }

  // Dragging a keyframe's diamond on the timeline retimes it, one undo step, never past its neighbours; a press on
  // the ruler goes to that frame and a drag scrubs; posed keys are filled, unposed ones hollow.
  void timelineRetimesAndScrubs() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(ShowExample(w));
    Document* d = w.document();
    TimelineWidget* t = w.timeline();
    QCOMPARE(t->first_frame(), 0);
    QCOMPARE(t->last_frame(), 84);
    const std::string start = ProjectText(d);
    const int steps = d->undo_stack()->count();
    const int y = t->MarkerCentre(2).y();
    // Keyframe 3 (frame 24) to frame 30.
    DragOn(t, t->MarkerCentre(2), QPoint(std::lround(t->XOf(30)), y));
    QCOMPARE(d->project().keyframes[2].frame, 30);
    QCOMPARE(d->current(), 2);
    QCOMPARE(w.frame(), 30);
    QCOMPARE(d->undo_stack()->count(), steps + 1);
    // Past the next keyframe (36): it stops a frame before it; past the previous (12): a frame after it.
    DragOn(t, t->MarkerCentre(2), QPoint(std::lround(t->XOf(50)), y));
    QCOMPARE(d->project().keyframes[2].frame, 35);
    DragOn(t, t->MarkerCentre(2), QPoint(std::lround(t->XOf(2)), y));
    QCOMPARE(d->project().keyframes[2].frame, 13);
    // The last keyframe can go later than the last frame shown so far, and the range follows.
    DragOn(t, t->MarkerCentre(7), QPoint(t->width() - 1, y));
    QVERIFY(d->project().keyframes[7].frame > 84);
    QCOMPARE(t->last_frame(), d->project().keyframes[7].frame);
    // A press and release without moving only goes to the keyframe.
    const int before_click = d->undo_stack()->count();
    QTest::mouseClick(t, Qt::LeftButton, Qt::NoModifier, t->MarkerCentre(4));
    QCOMPARE(d->undo_stack()->count(), before_click);
    QCOMPARE(w.frame(), 48);
    QCOMPARE(d->current(), 4);
    for (int i = 0; i < 4; ++i) d->undo_stack()->undo();
    QCOMPARE(ProjectText(d), start);
    QCOMPARE(d->undo_stack()->index(), steps);
    // The ruler: a press goes to the frame under it, a drag scrubs through the frames (keys become current).
    const int ruler = 8;
    QTest::mousePress(t, Qt::LeftButton, Qt::NoModifier, QPoint(std::lround(t->XOf(5)), ruler));
    QCOMPARE(w.frame(), 5);
    for (int f : {9, 12, 17}) {
      const QPoint p(std::lround(t->XOf(f)), ruler);
      QMouseEvent move(QEvent::MouseMove, p, t->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(t, &move);
      QCOMPARE(w.frame(), f);
      QCOMPARE(t->frame(), f);
      if (f == 12) QCOMPARE(d->current(), 1);
    }
    QTest::mouseRelease(t, Qt::LeftButton, Qt::NoModifier, QPoint(std::lround(t->XOf(17)), ruler));
    QCOMPARE(ProjectText(d), start);  // scrubbing edits nothing
    // Posed keys are filled, a new empty keyframe's diamond is hollow (white inside, red edge).
    d->SetCurrent(7);
    w.NewKeyframe();
    QCOMPARE(d->current(), 8);
    w.SetFrame(0);
    const QImage strip = t->grab().toImage();
    const QPoint posed = t->MarkerCentre(3), empty = t->MarkerCentre(8);
    QVERIFY(qGray(strip.pixel(posed)) < 120);
    QCOMPARE(strip.pixel(empty), qRgb(255, 255, 255));
    const QRgb edge = strip.pixel(empty + QPoint(0, 5));
    QVERIFY2(qRed(edge) > 150 && qGreen(edge) < 120, qPrintable(QString::number(edge, 16)));
    QDir().mkpath(APP_TEST_ARTEFACT_DIR);
    QVERIFY(t->grab().toImage().scaled(t->size() * 2).save(APP_TEST_ARTEFACT_DIR "/timeline-2x.png"));
    w.SetFrame(33);  // the playhead's number among the ruler's, which make room for it
    QVERIFY(t->grab().toImage().scaled(t->size() * 2).save(APP_TEST_ARTEFACT_DIR "/timeline-frame33-2x.png"));
  }

  // The ruler's numbers never overlap, whatever the width and the number of frames, and are no further apart
  // than they need be (1, 2, 5 × 10ⁿ frames).
  void timelineNumbersNeverOverlap() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(ShowExample(w));
    Document* d = w.document();
    TimelineWidget* t = w.timeline();
    for (const int last : {84, 300, 2000, 150000}) {
      if (last != 84) {
        QVERIFY(d->Edit("far", [last](io::Project& p) {
          p.keyframes.back().frame = last;
          return true;
        }));
      }
      for (const int width : {160, 400, 850, 1800}) {
        t->resize(width, t->height());
        for (const int frame : {0, last / 2, last}) {
          w.SetFrame(frame);
          const std::vector<TimelineWidget::Label> labels = t->Labels();
          QVERIFY2(labels.size() >= (width >= 400 ? 3u : 1u),
                   qPrintable(QString("%1 frames at %2 px").arg(last).arg(width)));
          for (size_t i = 1; i < labels.size(); ++i) {
            QVERIFY(labels[i - 1].rect.right() + 4 < labels[i].rect.left());
            QCOMPARE(labels[i].text.toInt() - labels[i - 1].text.toInt() >= t->label_step(), true);
          }
          for (const TimelineWidget::Label& label : labels) QVERIFY(t->rect().contains(label.rect));
        }
        // Had the step been the next smaller one, two numbers would touch.
        const int step = t->label_step();
        if (step > 1) {
          const int smaller = step % 5 == 0 && QString::number(step).startsWith('5') ? step * 2 / 5 : step / 2;
          QFont font = t->font();
          font.setPointSizeF(8);  // the ruler's
          const QFontMetrics metrics(font);
          QVERIFY(t->XOf(smaller) - t->XOf(0) < metrics.horizontalAdvance(QString::number(last)) + 12);
        }
      }
    }
  }

  // A thumbnail dragged along the strip moves that drawing there in one undo step; the frames stay where they
  // were. The offscreen platform's QDrag ends every drag at once (it has no drag loop), so the press and moves
  // that start the drag are sent to the strip for real and the drag's own events (enter, move, drop) are
  // synthesized with what the strip's drag carries. Drops of other things are not moves.
  void stripDragReordersKeyframes() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(ShowExample(w));
    Document* d = w.document();
    KeyframeStrip* strip = w.keyframe_strip();
    QWidget* viewport = strip->viewport();
    const io::Project start = d->project();
    const std::string start_text = ProjectText(d);
    const int steps = d->undo_stack()->count();
    // Keyframe 2 onto the left half of keyframe 5's thumbnail: it goes in front of it, fourth.
    const QPoint from = strip->visualItemRect(strip->item(1)).center();
    const QPoint to(strip->visualItemRect(strip->item(4)).left() + 8, from.y());
    QTest::mousePress(viewport, Qt::LeftButton, Qt::NoModifier, from);
    QCOMPARE(strip->currentRow(), 1);
    QCOMPARE(d->current(), 1);
    for (int s = 1; s <= 2; ++s) {  // the view takes the first as a drag's start, the second starts it
      const QPoint p = from + QPoint(s * QApplication::startDragDistance(), 0);
      QMouseEvent move(QEvent::MouseMove, p, viewport->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(viewport, &move);
    }
    QTest::mouseRelease(viewport, Qt::LeftButton, Qt::NoModifier, to);
    QCOMPARE(ProjectText(d), start_text);
    QCOMPARE(strip->count(), 8);
    std::unique_ptr<QMimeData> carried(strip->DragData(1));
    QDragEnterEvent enter(from, Qt::MoveAction, carried.get(), Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(viewport, &enter);
    QVERIFY(enter.isAccepted());
    QDragMoveEvent over(to, Qt::MoveAction, carried.get(), Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(viewport, &over);
    QVERIFY(over.isAccepted());
    // The insertion line, in front of keyframe 5.
    const QImage shown = viewport->grab().toImage();
    const QRgb line = shown.pixel(strip->visualItemRect(strip->item(4)).left() - 2, from.y());
    QVERIFY2(qBlue(line) > 150 && qRed(line) < 100, qPrintable(QString::number(line, 16)));
    QDropEvent dropped(to, Qt::MoveAction, carried.get(), Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(viewport, &dropped);
    QVERIFY(dropped.isAccepted());
    QCOMPARE(d->undo_stack()->count(), steps + 1);
    const std::vector<int> order = {0, 2, 3, 1, 4, 5, 6, 7};  // where each place's drawing came from
    for (size_t k = 0; k < order.size(); ++k) {
      QCOMPARE(d->project().keyframes[k].figure.joints_px, start.keyframes[order[k]].figure.joints_px);
      QCOMPARE(d->project().keyframes[k].frame, start.keyframes[k].frame);
    }
    QCOMPARE(d->current(), 3);
    QCOMPARE(strip->currentRow(), 3);
    QCOMPARE(strip->count(), 8);
    QVERIFY(strip->item(3)->text().endsWith("f36"));
    d->undo_stack()->undo();
    QCOMPARE(ProjectText(d), start_text);
    // The drop handler: a keyframe to the end; one of another strip (another window) and files are not moves here.
    auto drop = [&](QMimeData* mime, QPoint at) {  // as a drag ends: it enters, then drops
      QDragEnterEvent enter(at, Qt::MoveAction, mime, Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(viewport, &enter);
      QDropEvent event(at, Qt::MoveAction, mime, Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(viewport, &event);
      delete mime;
      return event.isAccepted();
    };
    const QPoint end(strip->visualItemRect(strip->item(7)).right() + 20, from.y());
    QVERIFY(drop(strip->DragData(0), end));
    QCOMPARE(d->project().keyframes[7].figure.joints_px, start.keyframes[0].figure.joints_px);
    QCOMPARE(d->project().keyframes[0].figure.joints_px, start.keyframes[1].figure.joints_px);
    QCOMPARE(d->current(), 7);
    d->undo_stack()->undo();
    KeyframeStrip other;
    other.addItem("a");
    other.addItem("b");
    QVERIFY(!drop(other.DragData(1), end));
    auto* files = new QMimeData;
    files->setUrls({QUrl::fromLocalFile("/nonexistent.json")});
    drop(files, end);  // goes on to the window, which tries to import it
    QVERIFY2(w.lastError().contains("nonexistent.json"), qPrintable(w.lastError()));
    QCOMPARE(ProjectText(d), start_text);
    // Ctrl+] still moves the current keyframe one place.
    d->SetCurrent(0);
    QTest::keyClick(&w, Qt::Key_BracketRight, Qt::ControlModifier);
    QCOMPARE(d->current(), 1);
    QCOMPARE(d->project().keyframes[1].figure.joints_px, start.keyframes[0].figure.joints_px);
  }

  // The View menu's onion-skin options change what the canvas draws: previous keyframes in blue, next in green,
  // more of them with a larger count, deeper with more opacity; they are remembered, but not by batch runs.
  void onionSkinOptionsChangeTheCanvas() {
    QSettings().remove("onion");
    {
      MainWindow w(KEYSKETCH_TEMPLATE_DIR);
      w.resize(1280, 800);
      w.show();
      QVERIFY(QTest::qWaitForWindowExposed(&w));
      QVERIFY(w.OpenProject(kExample));
      w.document()->SetCurrent(3);
      CanvasWidget* canvas = w.canvas();
      QVERIFY(canvas->lightbox());
      QCOMPARE(canvas->onion_skin(), CanvasWidget::OnionSkin{});  // the previous keyframe, half opaque
      auto grab = [&] { return canvas->grab().toImage(); };
      QTest::keyClick(&w, Qt::Key_O);  // off: the labels' blue only
      QVERIFY(!canvas->lightbox());
      const QImage off = grab();
      const int blue_off = CountBlue(off), strong_off = CountBlue(off, true);
      QCOMPARE(CountGreen(off), 0);
      QTest::keyClick(&w, Qt::Key_O);
      const QImage one = grab();
      const int blue_one = CountBlue(one);
      QVERIFY2(blue_one > blue_off + 300, qPrintable(QString("%1 vs %2").arg(blue_one).arg(blue_off)));
      QCOMPARE(CountGreen(one), 0);
      // Next keyframes too, through the menu.
      ClickMenuAction(w.findChild<QAction*>("onion-next"));
      QVERIFY(canvas->onion_skin().next);
      const int green_one = CountGreen(grab());
      QVERIFY2(green_one > 300, qPrintable(QString::number(green_one)));
      // Three on each side: more of both.
      ClickMenuAction(w.findChild<QAction*>("onion-count-3"));
      QCOMPARE(canvas->onion_skin().count, 3);
      const QImage three = grab();
      QVERIFY(CountBlue(three) - blue_off > 1.5 * (blue_one - blue_off));
      QVERIFY(CountGreen(three) > 1.5 * green_one);
      // Opacity: at 75% the nearest keyframes are deep blue, at 25% hardly any pixel is.
      ClickMenuAction(w.findChild<QAction*>("onion-opacity-75"));
      const int strong_75 = CountBlue(grab(), true) - strong_off;
      ClickMenuAction(w.findChild<QAction*>("onion-opacity-25"));
      const int strong_25 = CountBlue(grab(), true) - strong_off;
      QVERIFY2(strong_75 > 300 && strong_25 < strong_75 / 10,
               qPrintable(QString("%1 vs %2").arg(strong_75).arg(strong_25)));
      // Previous off: no blue beyond the labels', the green stays.
      ClickMenuAction(w.findChild<QAction*>("onion-previous"));
      const QImage next_only = grab();
      QVERIFY(CountBlue(next_only) < blue_off + 20);
      QVERIFY(CountGreen(next_only) > 300);
      QVERIFY(canvas->grab().save(APP_TEST_ARTEFACT_DIR "/onion-next-only.png"));
    }
    // The next window starts with them.
    const CanvasWidget::OnionSkin expected{false, true, 3, 0.25};
    {
      MainWindow w(KEYSKETCH_TEMPLATE_DIR);
      QCOMPARE(w.canvas()->onion_skin(), expected);
      QVERIFY(w.findChild<QAction*>("onion-count-3")->isChecked());
      QVERIFY(w.findChild<QAction*>("onion-opacity-25")->isChecked());
      QVERIFY(!w.findChild<QAction*>("onion-previous")->isChecked());
    }
    {  // A batch run changes its own, not the settings.
      MainWindow batch(KEYSKETCH_TEMPLATE_DIR);
      batch.SetBatch(true);
      batch.findChild<QAction*>("onion-count-1")->trigger();
      batch.findChild<QAction*>("onion-previous")->trigger();
      QCOMPARE(batch.canvas()->onion_skin().count, 1);
      QVERIFY(batch.canvas()->onion_skin().previous);
    }
    QCOMPARE(ReadOnionSkin(), expected);
    QSettings().remove("onion");
  }

  // Small things artists expect: a name saved without the extension gets it; File › New empties the timeline;
  // the first stroke on an empty project starts a keyframe; batch runs leave the recent files alone.
  void savingNewDrawingAndBatch() {
    QTemporaryDir dir;
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.OpenProject(kExample));
    QVERIFY(w.SaveProject(dir.filePath("shot")));
    QCOMPARE(w.document()->path(), dir.filePath("shot.keysketch"));
    QVERIFY(io::ReadProject(dir.filePath("shot.keysketch").toStdString(), KEYSKETCH_TEMPLATE_DIR).ok());
    w.SetFrame(40);
    QTest::keyClick(&w, Qt::Key_N, Qt::ControlModifier);
    QCOMPARE(w.document()->project().keyframes.size(), size_t{0});
    QCOMPARE(w.frame(), 0);
    QCOMPARE(w.timeline()->last_frame(), 0);
    DrawStroke(w.canvas(), {{300, 300}, {300, 600}});
    QCOMPARE(w.document()->project().keyframes.size(), size_t{1});
    QCOMPARE(w.document()->current(), 0);
    QCOMPARE(w.document()->project().keyframes[0].figure.joints_px.size(), size_t{2});
    w.document()->undo_stack()->undo();
    QCOMPARE(w.document()->project().keyframes.size(), size_t{0});

    const QStringList recent = QSettings().value("recent").toStringList();
    MainWindow batch(KEYSKETCH_TEMPLATE_DIR);
    batch.SetBatch(true);
    QVERIFY(batch.OpenProject(kExample));
    QVERIFY(batch.SaveProject(dir.filePath("batch.keysketch")));
    QCOMPARE(QSettings().value("recent").toStringList(), recent);
  }

  // The timeline shortcuts artists know: , . step frames, Alt+, Alt+. step keyframes, Ctrl+Return plays, O onion.
  void timelineShortcuts() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.OpenProject(kExample));
    QCOMPARE(w.frame(), 0);
    QTest::keyClick(&w, Qt::Key_Period);
    QCOMPARE(w.frame(), 1);
    QTest::keyClick(&w, Qt::Key_Period, Qt::AltModifier);
    QCOMPARE(w.frame(), 12);
    QCOMPARE(w.document()->current(), 1);
    QTest::keyClick(&w, Qt::Key_Comma);
    QCOMPARE(w.frame(), 11);
    QTest::keyClick(&w, Qt::Key_Comma, Qt::AltModifier);
    QCOMPARE(w.frame(), 0);
    const bool onion = w.canvas()->lightbox();
    QTest::keyClick(&w, Qt::Key_O);
    QCOMPARE(w.canvas()->lightbox(), !onion);
    QTest::keyClick(&w, Qt::Key_Return, Qt::ControlModifier);
    QVERIFY(w.playing());
    QTest::qWait(300);
    QVERIFY(w.frame() > 0);
    QTest::keyClick(&w, Qt::Key_Return, Qt::ControlModifier);
    QVERIFY(!w.playing());
    for (const char* key : {",", ".", "Alt+,", "Alt+.", "Ctrl+Return", "O"}) {
      QVERIFY2(w.ShortcutTable().contains(QKeySequence(key).toString(QKeySequence::NativeText).toHtmlEscaped()), key);
    }
  }

  // Export writes an animation our BVH reader reads back with a frame for every frame between the first and last
  // keys; keyframes without a pose are left out, and said so.
  void exportWritesTheAnimation() {
    QTemporaryDir dir;
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(w.OpenProject(kExample));
    const QString bvh = dir.filePath("jj.bvh");
    QVERIFY(w.ExportAnimation(bvh));
    Result<io::BvhClip> clip = io::ReadBvh(bvh.toStdString());
    QVERIFY2(clip.ok(), clip.error().c_str());
    QCOMPARE(static_cast<int>(clip->motion.rows()), 85);  // frames 0–84
    QVERIFY(w.ExportAnimation(dir.filePath("jj.glb")));
    QVERIFY(QFileInfo(dir.filePath("jj.glb")).size() > 1000);
    QVERIFY(!w.ExportAnimation(dir.filePath("jj.fbx")));
    QVERIFY(!QFile::exists(dir.filePath("jj.fbx")));
  }

  // File › Character: the orbit view shows the character's skinned mesh in the pose of every frame, the export is
  // the character with the animation (its own bones, a .glb as it came), the project keeps the character's path
  // relative to its folder (so a folder moved whole still finds it), undo takes it back, and a character that does
  // not load is refused in one line naming the file.
  void theAnimationIsShownAndExportedOnTheUsersCharacter() {
    QTemporaryDir dir;
    const QString folder = dir.filePath("shot");
    QVERIFY(QDir().mkpath(folder + "/characters"));
    const QString rig = folder + "/characters/hero.glb";
    QVERIFY(QFile::copy(KEYSKETCH_SOURCE_DIR "/fuzz/corpus/character/mixamo.glb", rig));
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(ShowExample(w));
    QVERIFY(w.orbit_view()->character() == std::nullopt);
    const QImage alone = w.orbit_view()->grab().toImage();
    QVERIFY2(w.ChooseCharacter(rig), qPrintable(w.lastError()));
    QVERIFY2(w.statusBar()->currentMessage().contains("hero.glb"), qPrintable(w.statusBar()->currentMessage()));
    const Skeleton& human = w.document()->skeleton();
    for (int f : {0, 5, 30, 84}) {
      w.SetFrame(f);
      const std::optional<retarget::PosedCharacter>& shown = w.orbit_view()->character();
      QVERIFY2(shown && !shown->vertices.empty(), qPrintable(QString("frame %1 has no character").arg(f)));
      // The character stands where the stick figure does: its root bone's origin on the template's root.
      const int root = w.document()->character()->map().bone_of_joint[human.root_joint];
      bool on_root = false;
      for (const auto& bone : shown->bones) {
        on_root |= bone.rig_bone == root && (bone.to - w.orbit_view()->joints()[human.root_joint]).norm() < 1e-6;
      }
      QVERIFY2(on_root, qPrintable(QString("frame %1").arg(f)));
    }
    w.SetFrame(0);
    const QImage with = w.orbit_view()->grab().toImage();
    QDir().mkpath(APP_TEST_ARTEFACT_DIR);
    with.save(APP_TEST_ARTEFACT_DIR "/orbit-character.png");
    // The mesh is drawn: skin-coloured pixels (light, warm, unsaturated; not the grid's cool grey nor the sides'
    // red and blue) cover many times what the stick figure's centre bones alone do.
    auto skin = [](const QImage& image) {
      int n = 0;
      for (int y = 30; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
          const QColor c = image.pixelColor(x, y);
          n += c.valueF() > 0.4 && c.hsvSaturationF() < 0.35 && c.red() > c.blue() + 10;
        }
      }
      return n;
    };
    QVERIFY2(skin(with) > 4 * skin(alone) + 500, qPrintable(QString("%1 vs %2").arg(skin(with)).arg(skin(alone))));

    // The export is the character with the animation: the same bones, names and tree, and more in the file.
    const QString out = dir.filePath("hero-jumping.glb");
    QVERIFY2(w.ExportAnimation(out), qPrintable(w.lastError()));
    Result<retarget::Character> in = retarget::ReadCharacter(rig.toStdString());
    Result<retarget::Character> exported = retarget::ReadCharacter(out.toStdString());
    QVERIFY2(exported.ok(), exported.error().c_str());
    QCOMPARE(exported->rig.bone_count(), in->rig.bone_count());
    for (int b = 0; b < in->rig.bone_count(); ++b) {
      QCOMPARE(exported->rig.bones[b].name, in->rig.bones[b].name);
      QCOMPARE(exported->rig.bones[b].parent, in->rig.bones[b].parent);
    }
    QCOMPARE(exported->mesh.triangles.size(), in->mesh.triangles.size());
    QVERIFY(QFileInfo(out).size() > QFileInfo(rig).size());
    QVERIFY(!w.ExportAnimation(dir.filePath("hero.bvh")));
    QVERIFY2(w.lastError().contains("a glTF character is written as .glb or .gltf"), qPrintable(w.lastError()));

    // Saved, the project names the character relative to its folder; the folder moved whole still finds it.
    QVERIFY(w.SaveProject(folder + "/jumping.keysketch"));
    Result<io::Project> saved = io::ReadProject((folder + "/jumping.keysketch").toStdString(), KEYSKETCH_TEMPLATE_DIR);
    QVERIFY2(saved.ok(), saved.error().c_str());
    QCOMPARE(saved->character, std::string("characters/hero.glb"));
    QVERIFY(QDir().rename(folder, dir.filePath("moved")));
    MainWindow b(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(b.OpenProject(dir.filePath("moved/jumping.keysketch")));
    QVERIFY(b.document()->character() != nullptr);
    QCOMPARE(QString::fromStdString(b.document()->project().character), dir.filePath("moved/characters/hero.glb"));

    // Undo goes back to the template's skeleton, redo to the character.
    w.document()->undo_stack()->undo();
    QVERIFY(w.document()->character() == nullptr);
    QVERIFY(w.orbit_view()->character() == std::nullopt);
    w.document()->undo_stack()->redo();
    QCOMPARE(w.document()->project().character, rig.toStdString());

    // A file that is no character is refused, naming it; the character before stays.
    const QString junk = dir.filePath("junk.glb");
    std::ofstream(junk.toStdString()) << "not a character";
    QVERIFY(!b.ChooseCharacter(junk));
    QVERIFY2(b.lastError().startsWith(junk + ": ") && !b.lastError().contains('\n'), qPrintable(b.lastError()));
    QVERIFY(b.document()->character() != nullptr);
    // A project whose character is gone opens, says so, and refuses to export on the template's skeleton instead.
    QVERIFY(QFile::remove(dir.filePath("moved/characters/hero.glb")));
    MainWindow c(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(c.OpenProject(dir.filePath("moved/jumping.keysketch")));
    QVERIFY2(c.lastError().contains("its character does not load") && c.lastError().contains("hero.glb"),
             qPrintable(c.lastError()));
    QVERIFY(!c.ExportAnimation(dir.filePath("x.glb")));
    QVERIFY2(c.lastError().contains("not exported") && c.lastError().contains("hero.glb"), qPrintable(c.lastError()));
    QVERIFY(!QFile::exists(dir.filePath("x.glb")));
    // File › No character puts it back on the template's skeleton.
    QVERIFY(c.ChooseCharacter(QString()));
    QVERIFY(c.ExportAnimation(dir.filePath("x.glb")));
  }

  // A character whose bones the artist maps with a file (File › Character's bone map…): the map is the file's,
  // the project keeps it beside the character (relative to its folder), and a map that does not fit is refused
  // with the character and its map before kept.
  void aCharactersBonesFollowTheArtistsMapFile() {
    QTemporaryDir dir;
    const QString rig = dir.filePath("hero.glb");
    QVERIFY(QFile::copy(KEYSKETCH_SOURCE_DIR "/fuzz/corpus/character/mixamo.glb", rig));
    // Mixamo's names, but the arms start at the clavicles' roots: not the map the names would choose.
    std::string map_text;
    {
      std::ifstream in(KEYSKETCH_SOURCE_DIR "/data/rig_maps/mixamo.json");
      map_text.assign(std::istreambuf_iterator<char>(in), {});
    }
    for (const char* side : {"Left", "Right"}) {
      const std::string arm = std::string("\"") + side + "Arm\"";
      const size_t at = map_text.find(arm);
      QVERIFY(at != std::string::npos);
      map_text.replace(at, arm.size(), std::string("\"") + side + "Shoulder\"");
    }
    map_text.replace(map_text.find("\"mixamo\""), 8, "\"hero from the clavicles\"");
    const QString map = dir.filePath("hero-map.json");
    std::ofstream(map.toStdString()) << map_text;

    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(ShowExample(w));
    QVERIFY2(w.ChooseCharacter(rig), qPrintable(w.lastError()));
    const Skeleton& human = w.document()->skeleton();
    const int l_shoulder = human.FindJoint("l_shoulder");
    auto bone_name = [&](int joint) {
      const retarget::CharacterPoser* c = w.document()->character();
      return c->character().rig.bones[c->map().bone_of_joint[joint]].name;
    };
    QCOMPARE(bone_name(l_shoulder), std::string("mixamorig:LeftArm"));
    QVERIFY2(w.ChooseCharacter(rig, map), qPrintable(w.lastError()));
    QCOMPARE(bone_name(l_shoulder), std::string("mixamorig:LeftShoulder"));
    QVERIFY2(w.statusBar()->currentMessage().contains("hero from the clavicles"),
             qPrintable(w.statusBar()->currentMessage()));
    QVERIFY(w.ExportAnimation(dir.filePath("out.glb")));

    QVERIFY(w.SaveProject(dir.filePath("shot.keysketch")));
    Result<io::Project> saved = io::ReadProject(dir.filePath("shot.keysketch").toStdString(), KEYSKETCH_TEMPLATE_DIR);
    QVERIFY2(saved.ok(), saved.error().c_str());
    QCOMPARE(saved->character_map, std::string("hero-map.json"));
    MainWindow b(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(b.OpenProject(dir.filePath("shot.keysketch")));
    QVERIFY(b.document()->character() != nullptr);
    QCOMPARE(b.document()->character()->map().bone_of_joint[l_shoulder],
             w.document()->character()->map().bone_of_joint[l_shoulder]);

    // A map naming a bone the rig does not have: refused in one line naming the map; the map before stays.
    const QString wrong = dir.filePath("wrong-map.json");
    std::string wrong_text = map_text;
    wrong_text.replace(wrong_text.find("\"Head\""), 6, "\"Skull\"");
    std::ofstream(wrong.toStdString()) << wrong_text;
    QVERIFY(!w.ChooseCharacter(rig, wrong));
    QVERIFY2(w.lastError().contains("Skull") && !w.lastError().contains('\n'), qPrintable(w.lastError()));
    QCOMPARE(bone_name(l_shoulder), std::string("mixamorig:LeftShoulder"));
    QCOMPARE(w.document()->project().character_map, map.toStdString());
    // Undo goes back to the map from the names.
    w.document()->undo_stack()->undo();
    QCOMPARE(bone_name(l_shoulder), std::string("mixamorig:LeftArm"));
  }

  // The orbit view's angle is saved with the project and comes back when it opens; turning the view is no
  // undoable edit, and undoing an edit does not turn it back.
  void theOrbitAngleIsSavedWithTheProject() {
    QTemporaryDir dir;
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(ShowExample(w));
    PoseView* orbit = w.orbit_view();
    const double yaw = orbit->style().yaw_deg, pitch = orbit->style().pitch_deg;
    QVERIFY(w.document()->Edit("squash", [](io::Project& p) {
      p.squashiness = 0.5;
      return true;
    }));
    const int steps = w.document()->undo_stack()->count();
    const QPoint middle = orbit->rect().center();
    QTest::mousePress(orbit, Qt::LeftButton, Qt::NoModifier, middle);
    QMouseEvent move(QEvent::MouseMove, QPointF(middle + QPoint(60, 20)),
                     orbit->mapToGlobal(QPointF(middle + QPoint(60, 20))), Qt::NoButton, Qt::LeftButton,
                     Qt::NoModifier);
    QApplication::sendEvent(orbit, &move);
    QTest::mouseRelease(orbit, Qt::LeftButton, Qt::NoModifier, middle + QPoint(60, 20));
    QCOMPARE(orbit->style().yaw_deg, yaw + 30);
    QCOMPARE(orbit->style().pitch_deg, pitch + 10);
    QCOMPARE(w.document()->undo_stack()->count(), steps);
    w.document()->undo_stack()->undo();
    QCOMPARE(orbit->style().yaw_deg, yaw + 30);
    QCOMPARE(w.document()->project().orbit_yaw_deg, yaw + 30);

    QVERIFY(w.SaveProject(dir.filePath("turned.keysketch")));
    MainWindow b(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(b.OpenProject(dir.filePath("turned.keysketch")));
    QCOMPARE(b.orbit_view()->style().yaw_deg, yaw + 30);
    QCOMPARE(b.orbit_view()->style().pitch_deg, pitch + 10);
    // A new project starts at the default view again.
    QVERIFY(b.document()->Reset(io::Project{}, QString()).ok());
    QCOMPARE(b.orbit_view()->style().yaw_deg, yaw);
  }

  // The export's frame rate and range: frames 5–30 of the example give a BVH of 26 frames at the asked rate whose
  // first frame is the in-between the whole animation has at frame 5, a key inside where it was, and its last
  // frame the whole animation's frame 30; a range outside the keys is refused.
  void exportRangeAndFrameRate() {
    QTemporaryDir dir;
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    QVERIFY(w.OpenProject(kExample));
    const QString whole_path = dir.filePath("whole.bvh"), range_path = dir.filePath("range.bvh");
    QVERIFY(w.ExportAnimation(whole_path));
    ExportOptions options;
    options.fps = 30;
    options.first_frame = 5;
    options.last_frame = 30;
    QVERIFY2(w.ExportAnimation(range_path, options), qPrintable(w.lastError()));
    Result<io::BvhClip> whole = io::ReadBvh(whole_path.toStdString());
    Result<io::BvhClip> range = io::ReadBvh(range_path.toStdString());
    QVERIFY(whole.ok() && range.ok());
    QCOMPARE(whole->frame_count(), 85);
    QCOMPARE(range->frame_count(), 26);
    QVERIFY(std::abs(range->frame_time_s - 1 / 30.0) < 1e-9);
    QVERIFY(std::abs(whole->frame_time_s - 1 / 24.0) < 1e-9);
    auto same = [](const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
      if (a.size() != b.size()) return false;
      for (size_t j = 0; j < a.size(); ++j) {
        if ((a[j] - b[j]).norm() > 1e-6) return false;
      }
      return true;
    };
    for (const auto& [in_range, in_whole] : {std::pair{0, 5}, {3, 8}, {7, 12}, {19, 24}, {25, 30}}) {
      QVERIFY2(same(io::BvhWorldPositions(*range, in_range), io::BvhWorldPositions(*whole, in_whole)),
               qPrintable(QString("range frame %1 is not frame %2").arg(in_range).arg(in_whole)));
    }
    // The first frame is the sampled in-between at frame 5, joint by joint.
    const Document* d = w.document();
    std::vector<std::vector<Eigen::Vector3d>> keys;
    animate::AnimationOptions made;
    for (size_t k = 0; k < d->project().keyframes.size(); ++k) {
      keys.push_back(d->evaluation().keyframes[k].optimized);
      made.key_frames.push_back(d->project().keyframes[k].frame);
    }
    Result<animate::Animation> animation = animate::MakeAnimation(d->skeleton(), keys, made);
    QVERIFY(animation.ok());
    const std::vector<Eigen::Vector3d> sampled =
        animate::JointPositions(d->skeleton(), animate::SampleAnimation(*animation, 5));
    const std::vector<std::string> names = io::BvhJointNames(*animation);
    const std::vector<Eigen::Vector3d> first = io::BvhWorldPositions(*range, 0);
    for (size_t j = 0; j < names.size(); ++j) {
      const auto at = std::find_if(range->joints.begin(), range->joints.end(),
                                   [&](const io::BvhJoint& b) { return b.name == names[j]; });
      QVERIFY2(at != range->joints.end(), names[j].c_str());
      QVERIFY2((first[at - range->joints.begin()] - sampled[j]).norm() < 1e-6, names[j].c_str());
    }
    // The frame rate alone, and one frame.
    options = {};
    options.fps = 12;
    QVERIFY(w.ExportAnimation(range_path, options));
    QCOMPARE(io::ReadBvh(range_path.toStdString())->frame_count(), 85);
    options.first_frame = options.last_frame = 40;
    QVERIFY(w.ExportAnimation(range_path, options));
    range = io::ReadBvh(range_path.toStdString());
    QCOMPARE(range->frame_count(), 1);
    QVERIFY(same(io::BvhWorldPositions(*range, 0), io::BvhWorldPositions(*whole, 40)));
    QVERIFY(w.ExportAnimation(dir.filePath("range.glb"), {24, 5, 30}));
    QVERIFY(QFileInfo(dir.filePath("range.glb")).size() > 1000);
    // The dialog offers the project's rate and the posed keys' frames, and keeps the range the right way round.
    ExportDialog dialog(d->project().fps, 0, 84, &w);
    QCOMPARE(dialog.options().fps, 24.0);
    QCOMPARE(dialog.options().first_frame, std::optional<int>(0));
    QCOMPARE(dialog.options().last_frame, std::optional<int>(84));
    const QList<QSpinBox*> boxes = dialog.findChildren<QSpinBox*>();
    QCOMPARE(boxes.size(), 2);
    boxes[0]->setValue(50);
    boxes[1]->setValue(20);
    QCOMPARE(dialog.options().first_frame, std::optional<int>(20));
    boxes[1]->setValue(200);
    QCOMPARE(dialog.options().last_frame, std::optional<int>(84));
    dialog.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dialog));
    QDir().mkpath(APP_TEST_ARTEFACT_DIR);
    QVERIFY(dialog.grab().save(APP_TEST_ARTEFACT_DIR "/export-dialog.png"));
    // Outside the keys, or the wrong way round: refused, nothing written.
    for (const ExportOptions& wrong : {ExportOptions{0, -1, 30}, ExportOptions{0, 5, 85}, ExportOptions{0, 30, 5}}) {
      QVERIFY(!w.ExportAnimation(dir.filePath("wrong.bvh"), wrong));
      QVERIFY(w.lastError().contains("not within the animation"));
      QVERIFY(!QFile::exists(dir.filePath("wrong.bvh")));
    }
  }

  // A picture of the main window with the example loaded: a real picture, kept as a test artefact.
  void screenshotOfTheMainWindow() {
    MainWindow w(KEYSKETCH_TEMPLATE_DIR);
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.OpenProject(kExample));
    const QImage image = w.grab().toImage();
    QDir().mkpath(APP_TEST_ARTEFACT_DIR);
    QVERIFY(image.save(APP_TEST_ARTEFACT_DIR "/main_window.png"));
    std::set<QRgb> colours;
    int dark = 0;
    for (int y = 0; y < image.height(); y += 2) {
      for (int x = 0; x < image.width(); x += 2) {
        colours.insert(image.pixel(x, y));
        dark += qGray(image.pixel(x, y)) < 80;
      }
    }
    QVERIFY2(colours.size() > 200, "too few colours for a drawn window");
    QVERIFY(dark > image.width() * image.height() / 4 / 20);  // the dark pose views and the figure's ink
    // The canvas shows the figure: dark ink where its bones are.
    const QImage canvas = w.canvas()->grab().toImage();
    const Figure& f = w.document()->project().keyframes[0].figure;
    int inked = 0;
    for (auto [a, b] : f.bones) {
      const QPointF mid = (w.canvas()->ToWidget(f.joints_px[a]) + w.canvas()->ToWidget(f.joints_px[b])) / 2;
      inked += qGray(canvas.pixel(mid.toPoint())) < 100;
    }
    QVERIFY(inked >= static_cast<int>(f.bones.size()) - 1);
  }

 private:
  QTemporaryDir user_data_;
};

QTEST_MAIN(AppTest)
#include "app_test.moc"
