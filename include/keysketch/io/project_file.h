// Project files (docs/project-file.md): what the app saves — the template, the animation settings and every
// keyframe as drawn (possibly half-drawn), with the user's labeling and pinned bones. Template joint and bone
// names are resolved against the project's template when read, so a project never refers to a joint that is not
// there.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "keysketch/core/figure.h"
#include "keysketch/core/keyframe_choice.h"
#include "keysketch/core/limits.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::io {

// More keyframes than this are refused when reading (and the app refuses to add them); docs/limits.md.
inline constexpr int kMaxProjectKeyframes = kMaxKeyframes;
// Joints per drawn keyframe (keysketch/core/limits.h).
inline constexpr int kMaxProjectJoints = kMaxDrawnJoints;

struct ProjectKeyframe {
  int frame = 0;                  // frame number; strictly increasing along the keyframes
  Figure figure;                  // as drawn; need not be complete (ValidateFigure may fail while drawing)
  std::vector<int> bone_strokes;  // per bone: the pen stroke that drew it (deleting a stroke deletes its bones)
  std::string image;              // the scan under the figure, relative to the project file's folder; or empty
  // When the image is a photo taken at an angle: the page's corners in it (top-left, top-right, bottom-right,
  // bottom-left, photo pixels) and the size of the flattened page the joints are in; else empty.
  std::vector<Eigen::Vector2d> image_corners;
  Eigen::Vector2d image_page_size = Eigen::Vector2d::Zero();
  // Why the scan could not read this keyframe's figure from its image, in a person's words (the keyframe keeps its
  // place, the image to trace over); empty otherwise. Shown while the keyframe has no drawing.
  std::string note;
  std::optional<Labeling> labeling;  // the user's labeling (figure joint → template joint), or automatic
  BonePins pins;                     // empty, or one per template bone
};

struct Project {
  std::string template_name = "human";  // the template's name: a bundled one's, or the one in `template_file`
  // The artist's own template (a template file, NAME.json: `keysketch template from-drawing`), relative to the
  // project file's folder like `character`; empty: the bundled template `template_name`.
  std::string template_file;
  bool template_auto = true;  // the template follows the drawings (the one they fit), else the artist chose it
  double fps = 24;
  double squashiness = 0.3;      // [0, 1], eq. 8 (docs/optimization.md)
  bool optimize = true;          // optimize the chosen poses together
  bool longest_lengths = false;  // bone lengths: longest drawn over the keyframes, else the template's (a lone keyframe
                                 // drawn at its longest would be flat)
  // The user's character the animation is shown on and exported to (.glb, .gltf, .bvh; docs/retargeting.md),
  // relative to the project file's folder; empty: the template's own skeleton.
  std::string character;
  // The bone map for the character (the joint-map format), relative like `character`; empty: chosen from the
  // bone names or the tree's shape.
  std::string character_map;
  // The app's orbit view, degrees: turned about the vertical (0: the drawn viewpoint) and tilted to look down.
  // A view setting, saved with the project as Blender saves its views; not an undoable edit.
  double orbit_yaw_deg = 55;
  double orbit_pitch_deg = 15;
  std::vector<ProjectKeyframe> keyframes;
};

// The template a project is for, as LoadSkeleton and Shot::Create take it: its template file as opened from the
// folder of the project file at `project_path`, else the bundled template's name.
std::string ProjectTemplate(const Project& project, const std::string& project_path);

// Reads a project; its template (ProjectTemplate: bundled ones from `template_dir`) is loaded to check the
// keyframes' labels and pins against. Messages name the file and the
// place: "walk.keysketch: /keyframes/3/pins/l_shin: unknown bone 'l_shin'".
Result<Project> ReadProject(const std::string& path, const std::string& template_dir);
// As ReadProject for text in memory; `name` stands for the file in messages.
Result<Project> ParseProject(const std::string& json_text, const std::string& name, const std::string& template_dir);

// The project as JSON text (one keyframe per few lines, so that a diff of two saves is readable).
std::string ProjectToJson(const Project& project, const Skeleton& skeleton);

// Checks a project in memory the way ParseProject checks a file: frames increasing, indices in range, finite
// coordinates, pins and labelings sized to the template.
Status ValidateProject(const Project& project, const Skeleton& skeleton, const std::string& name);

}  // namespace keysketch::io
