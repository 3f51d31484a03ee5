// The KeySketch window: the keyframe strip, the canvas, the pose views, the suggestions, the squashiness slider
// and the timeline, with menus for projects, import and export. Autosaves, and offers recovery after a crash.
#pragma once

#include <QElapsedTimer>
#include <QMainWindow>
#include <QPointer>
#include <QTimer>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "autosave.h"
#include "canvas_widget.h"
#include "document.h"
#include "export_dialog.h"
#include "keyframe_strip.h"
#include "page_reader.h"
#include "pose_view.h"
#include "suggestion_strip.h"
#include "timeline_widget.h"

class QAction;
class QCheckBox;
class QLabel;
class QListWidget;
class QHBoxLayout;
class QMenu;
class QProgressDialog;
class QSlider;
class QSpinBox;
class QSplitter;
class QToolButton;

namespace keysketch::app {

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QString template_dir, QWidget* parent = nullptr);

  Document* document() { return &document_; }
  CanvasWidget* canvas() { return canvas_; }
  SuggestionStrip* suggestions() { return suggestions_; }
  PoseView* front_view() { return front_; }
  PoseView* orbit_view() { return orbit_; }
  QSlider* squash_slider() { return squash_; }

  // Each returns false and shows why (status bar and lastError()) when it fails; nothing is changed then.
  bool OpenProject(const QString& path);
  // Adds `.keysketch` to a name without it.
  bool SaveProject(const QString& path);
  // Adds the figures found on each image as keyframes, in reading order, one undo step.
  bool ImportImages(const QStringList& paths);
  // Adds figure files (docs/figures.md) as keyframes.
  bool ImportFigures(const QStringList& paths);
  // Writes the animation through the posed keyframes: .bvh, .glb or .gltf by the name's extension; by default at
  // the project's fps from the first posed keyframe to the last, else as `options` say (File › Export asks).
  bool ExportAnimation(const QString& path, const ExportOptions& options = {});
  // Shows and exports the animation on the character at `path` (.glb, .gltf, .bvh), its bones mapped by the map
  // file `map_path` (docs/retargeting.md) or, when that is empty, by their names or the tree's shape; an empty
  // path goes back to the template's skeleton. False, with the reason shown, when it does not load.
  bool ChooseCharacter(const QString& path, const QString& map_path = QString());
  // Puts the project on the artist's own template file (Template › Template File…). False, with the reason shown,
  // when it does not load.
  bool ChooseTemplateFile(const QString& path);
  // Template › New Template From Keyframe: the character's own template from the current keyframe, drawn in its
  // rest pose (docs/templates.md), written to `path` (its name the file's; its learned prior beside it) and used
  // for the project. False, with the reason shown, when the drawing fits no bundled template or a file cannot be
  // written.
  bool MakeTemplateFromKeyframe(const QString& path);  // ".json" is added to `path` when it lacks it
  void NewKeyframe();
  // Adopts the suggestion flipping `bone` in the current keyframe: pins the bone to its flipped direction.
  void AdoptFlip(int bone);
  // Keyframe › Turn around: the current keyframe's figure seen from behind — left and right swapped, depths
  // reversed — in one undoable step.
  void TurnAround();

  int frame() const { return frame_; }
  void SetFrame(int frame);
  bool playing() const { return play_timer_.isActive(); }
  // Plays in real time from the current frame at the project's fps: a frame whose time came while the last one was
  // still being drawn is skipped, so the timing is the animation's (counted in frames_dropped()).
  void SetPlaying(bool play);
  int frames_dropped() const { return frames_dropped_; }
  // Says what went wrong: the status bar, and a dialog with the whole report when someone can see it.
  void ShowError(const QString& message);
  // The last error shown, for tests; empty when none since the last success.
  const QString& lastError() const { return last_error_; }

  // Autosave (app/autosave.h): one file per project and per unsaved window, in AutosaveFolder().
  static QString AutosaveFolder();
  const Autosave& autosave() const { return autosave_; }
  // What the user answers when lost work is found: recover it, discard it, or nobody was asked (batch, tests).
  enum class Recovery { kRecover, kDiscard, kNotAsked };
  void SetRecoveryPrompt(std::function<Recovery(const QString& question)> prompt) { prompt_ = std::move(prompt); }
  // At a start with nothing to open: offers the newest autosave no running window holds. True when recovered.
  bool RecoverAutosave();
  void WriteAutosave();
  // Batch runs (--export, --screenshot) leave the user's settings (recent files, window layout) alone.
  void SetBatch(bool batch);
  // The window's size, place and splitters as the user left them (kept in the settings at a normal close).
  void RestoreLayout();
  void SaveLayout() const;
  // Panels a test checks are on screen.
  TimelineWidget* timeline() { return timeline_; }
  KeyframeStrip* keyframe_strip() { return strip_; }
  // Every shortcut and what it does, as shown by Help › Shortcuts.
  QString ShortcutTable() const;

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  // SetFrame without restarting the playback clock.
  void ShowFrame(int frame);
  void BuildActions();  // the menus below, the Template menu and the toolbar
  // A menu item with its shortcut (listed in Help › Shortcuts), also working with the menu bar hidden.
  template <typename Slot>
  QAction* AddAction(QMenu* menu, const QString& text, const QKeySequence& key, Slot slot);
  void BuildFileMenu();  // its parts:
  void AddProjectItems(QMenu* file);
  void AddImportExportItems(QMenu* file);
  void AddCharacterItems(QMenu* file);
  std::vector<QAction*> BuildEditMenu();  // returns the canvas's tools
  QAction* BuildKeyframeMenu();           // returns New keyframe
  void BuildViewMenu();
  void BuildPlaybackMenu();
  void BuildHelpMenu();
  void BuildToolBar(QAction* add_key, const std::vector<QAction*>& tools);
  void BuildLayout();  // the strip above the canvas and the pose panel, the timeline row below
  void BuildKeyframeStrip();
  QWidget* BuildPosePanel();  // the pose views and squashiness over the suggestions
  QHBoxLayout* BuildSquashRow();
  QWidget* BuildSuggestions();
  QHBoxLayout* BuildTimelineRow();
  void FitToScreen();
  void Refresh();       // everything from the document
  void RefreshPoses();  // the pose views and suggestions for the current frame
  void RefreshStrip();
  void RefreshTitle();
  void ShowStatus(const QString& message);
  void StepFrame(int delta);
  void StepKeyframe(int delta);
  // Moves keyframe `from`'s drawing to place `to`; the frames stay in order where they are.
  void MoveKeyframe(int from, int to);
  void DeleteKeyframe();
  void CopyFigure();
  void PasteFigure();
  // ImportImages's steps: one page read on another thread while the window keeps drawing (nothing when the user
  // cancelled), the keyframes of a page read, and the keyframes added as one undo step (false, with the problem
  // said, when the project would hold too many).
  std::optional<PageRead> ReadPageWaiting(const QString& path, QProgressDialog* progress) const;
  std::vector<io::ProjectKeyframe> PageKeyframes(PageRead* page, const QString& path, int* frame) const;
  bool AddKeyframes(const QString& undo_text, const std::vector<io::ProjectKeyframe>& added, QStringList* problems);
  static QString KeyframeLimit();  // "A project holds at most 10000 keyframes"
  void AddRecent(const QString& path);
  void RebuildRecentMenu();
  bool ConfirmDiscard();
  QString DialogFolder() const;
  // The largest page an import reads (File › Largest page to read), pixels.
  std::int64_t MaxPagePixels() const;
  // Loads `orphan` as unsaved work of its project when the user says so; removes it when they decline.
  bool OfferRecovery(const Autosave::Orphan& orphan, const QString& question);
  int FrameRangeEnd() const;
  int KeyframeAtFrame(int frame) const;

  Document document_;
  CanvasWidget* canvas_ = nullptr;
  PoseView* front_ = nullptr;
  PoseView* orbit_ = nullptr;
  SuggestionStrip* suggestions_ = nullptr;
  KeyframeStrip* strip_ = nullptr;
  QSplitter* main_splitter_ = nullptr;
  QSplitter* side_splitter_ = nullptr;
  QSlider* squash_ = nullptr;
  QLabel* squash_label_ = nullptr;
  QLabel* suggestions_label_ = nullptr;
  QCheckBox* compare_ = nullptr;
  TimelineWidget* timeline_ = nullptr;
  QLabel* frame_label_ = nullptr;
  QSpinBox* key_frame_ = nullptr;
  QCheckBox* loop_ = nullptr;
  QToolButton* play_button_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  QList<QAction*> shortcut_actions_;
  QAction* lightbox_action_ = nullptr;
  QAction* character_map_ = nullptr;  // File › Character's bone map…, for a project with a character
  // What each keyframe strip item's icon shows.
  struct StripIcon {
    Figure figure;
    bool posed = false;
    bool operator==(const StripIcon&) const = default;
  };
  std::vector<std::optional<StripIcon>> strip_icons_;
  QTimer play_timer_;
  QElapsedTimer play_clock_;  // since play_from_ was shown
  int play_from_ = 0;
  int frames_dropped_ = 0;  // by the last playback
  QTimer autosave_timer_;
  Autosave autosave_;
  std::function<Recovery(const QString&)> prompt_;
  bool batch_ = false;
  int frame_ = 0;
  bool refreshing_ = false;
  QString last_error_;
};

}  // namespace keysketch::app
