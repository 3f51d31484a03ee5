// Joint maps: the shipped map files, their error messages, choosing a map by joint names, unit and axis
// conversion, and, over every shared clip, that the mapped human is upright, plausibly proportioned and has its
// left on its left.
#include "keysketch/io/mocap_map.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace keysketch::io {
namespace {

const char* const kMapsDir = KEYSKETCH_SOURCE_DIR "/data/mocap_maps";
const char* const kMocapDir = KEYSKETCH_SHARED_DATA_DIR "/mocap";

// The `human` template's joints and bones (parent → child).
const std::vector<std::string> kHumanJoints = {"head",    "neck",       "pelvis",  "l_shoulder", "l_elbow",
                                               "l_wrist", "r_shoulder", "r_elbow", "r_wrist",    "l_hip",
                                               "l_knee",  "l_ankle",    "r_hip",   "r_knee",     "r_ankle"};
enum Human {
  kHead,
  kNeck,
  kPelvis,
  kLShoulder,
  kLElbow,
  kLWrist,
  kRShoulder,
  kRElbow,
  kRWrist,
  kLHip,
  kLKnee,
  kLAnkle,
  kRHip,
  kRKnee,
  kRAnkle
};
struct Bone {
  Human parent;
  Human child;
};
const std::vector<Bone> kHumanBones = {
    {kPelvis, kNeck},    {kNeck, kHead},        {kNeck, kLShoulder}, {kLShoulder, kLElbow}, {kLElbow, kLWrist},
    {kNeck, kRShoulder}, {kRShoulder, kRElbow}, {kRElbow, kRWrist},  {kPelvis, kLHip},      {kLHip, kLKnee},
    {kLKnee, kLAnkle},   {kPelvis, kRHip},      {kRHip, kRKnee},     {kRKnee, kRAnkle}};

Result<std::vector<MocapMap>> ShippedMaps() { return ReadMocapMaps(kMapsDir); }

// A one-frame clip: a 6-channel root and 3-channel children, all at rest.
BvhClip FlatClip(const std::vector<std::string>& names) {
  BvhClip clip;
  clip.frame_time_s = 1.0 / 30;
  int channel = 0;
  for (size_t j = 0; j < names.size(); ++j) {
    BvhJoint joint;
    joint.name = names[j];
    joint.parent = j == 0 ? -1 : 0;
    joint.offset = j == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(static_cast<double>(j), 0, 0);
    joint.channels = {BvhChannel::kXrotation, BvhChannel::kYrotation, BvhChannel::kZrotation};
    if (j == 0) {
      joint.channels.insert(joint.channels.begin(),
                            {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition});
    }
    joint.first_channel = channel;
    channel += static_cast<int>(joint.channels.size());
    clip.joints.push_back(joint);
  }
  clip.motion = Eigen::MatrixXd::Zero(1, channel);
  return clip;
}

std::vector<std::string> SourceJoints(const MocapMap& map) {
  std::vector<std::string> names;
  for (const auto& [template_joint, source] : map.joints) names.push_back(source);
  return names;
}

const MocapMap* FindMap(const std::vector<MocapMap>& maps, const std::string& name) {
  for (const MocapMap& map : maps) {
    if (map.name == name) return &map;
  }
  return nullptr;
}

// ---- The shipped map files.

TEST(ShippedMaps, OnePerConventionCoveringTheHumanTemplate) {
  Result<std::vector<MocapMap>> maps = ShippedMaps();
  ASSERT_TRUE(maps.ok()) << maps.error();
  std::vector<std::string> names;
  for (const MocapMap& map : *maps) names.push_back(map.name);
  EXPECT_EQ(names, (std::vector<std::string>{"bandai", "cmu-asf", "cmu-hahne", "meta"}));
  const std::set<std::string> human(kHumanJoints.begin(), kHumanJoints.end());
  for (const MocapMap& map : *maps) {
    SCOPED_TRACE(map.name);
    EXPECT_EQ(map.template_name, "human");
    std::set<std::string> mapped;
    for (const auto& [template_joint, source] : map.joints) mapped.insert(template_joint);
    EXPECT_EQ(mapped, human);
    EXPECT_EQ(map.joints.size(), human.size());
  }
}

TEST(ShippedMaps, UnitsAxesAndTranslationRulesFollowTheReadme) {
  Result<std::vector<MocapMap>> maps = ShippedMaps();
  ASSERT_TRUE(maps.ok()) << maps.error();
  struct Expected {
    double metres_per_unit;
    char up_axis;
    NonRootTranslation non_root;
  };
  const std::map<std::string, Expected> expected = {
      {"cmu-asf", {0.0254, 'Z', NonRootTranslation::kIgnore}},
      {"cmu-hahne", {0.0254 / 0.45, 'Y', NonRootTranslation::kReplaceOffset}},
      {"meta", {0.0254, 'Z', NonRootTranslation::kReplaceOffset}},
      {"bandai", {0.01, 'Y', NonRootTranslation::kReplaceOffset}},
  };
  for (const MocapMap& map : *maps) {
    SCOPED_TRACE(map.name);
    const Expected& e = expected.at(map.name);
    EXPECT_NEAR(map.metres_per_unit, e.metres_per_unit, 1e-12);
    EXPECT_EQ(map.up_axis, e.up_axis);
    EXPECT_EQ(map.non_root, e.non_root);
  }
  // Spot checks of the README's table, where a plausible guess would be wrong.
  auto source = [&](const std::string& map_name, const std::string& template_joint) {
    for (const auto& [t, s] : FindMap(*maps, map_name)->joints) {
      if (t == template_joint) return s;
    }
    return std::string();
  };
  EXPECT_EQ(source("cmu-asf", "neck"), "lclavicle");
  EXPECT_EQ(source("cmu-hahne", "neck"), "lowerneck");
  EXPECT_EQ(source("meta", "l_shoulder"), "LeftArm");
  EXPECT_EQ(source("bandai", "l_hip"), "UpperLeg_L");
}

// ---- Map file errors.

const std::string kValidMap = R"({
  "name": "test", "template": "human", "metres_per_unit": 0.01, "up_axis": "Y",
  "non_root_translation": "replace_offset", "joints": {"pelvis": "Hips", "head": "Head"}
})";

TEST(ParseMocapMap, ReadsAValidMapInFileOrder) {
  Result<MocapMap> map = ParseMocapMap(kValidMap, "test.json");
  ASSERT_TRUE(map.ok()) << map.error();
  EXPECT_EQ(map->name, "test");
  EXPECT_EQ(map->joints, (std::vector<std::pair<std::string, std::string>>{{"pelvis", "Hips"}, {"head", "Head"}}));
}

TEST(ParseMocapMap, ErrorsNameTheFileTheFieldAndTheReason) {
  auto with = [](const std::string& from, const std::string& to) {
    std::string text = kValidMap;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[1, 2]", "m.json: : must be a JSON object"},
      {with("\"name\": \"test\"", "\"name\": \"\""), "m.json: /name: must be a non-empty string"},
      {with("\"name\": \"test\", ", ""), "m.json: /name: missing"},
      {with("\"template\"", "\"templet\""), "m.json: /templet: unknown key"},
      {with("0.01", "-1"), "m.json: /metres_per_unit: must be a positive number"},
      {with("0.01", "\"cm\""), "m.json: /metres_per_unit: must be a positive number"},
      {with("\"up_axis\": \"Y\"", "\"up_axis\": \"X\""), "m.json: /up_axis: must be \"Y\" or \"Z\", not \"X\""},
      {with("\"replace_offset\"", "\"add\""),
       "m.json: /non_root_translation: must be \"replace_offset\" or \"ignore\", not \"add\""},
      {with("{\"pelvis\": \"Hips\", \"head\": \"Head\"}", "{}"),
       "m.json: /joints: must be a non-empty object (template joint: source joint)"},
      {with("\"Head\"", "3"), "m.json: /joints/head: must be a non-empty string (a source joint name)"},
      {with("\"Head\"", "\"Hips\""), "m.json: /joints/head: source joint \"Hips\" is used twice"},
  };
  for (const auto& [text, message] : cases) {
    Result<MocapMap> map = ParseMocapMap(text, "m.json");
    ASSERT_FALSE(map.ok()) << text;
    EXPECT_EQ(map.error(), message);
  }
  Result<MocapMap> broken = ParseMocapMap("{\"name\": ", "m.json");
  ASSERT_FALSE(broken.ok());
  // Located like every JSON reader's errors: line 1, column 10, just past the end.
  EXPECT_EQ(broken.error().rfind("m.json:1:10: not valid JSON: ", 0), 0u) << broken.error();
}

TEST(ReadMocapMaps, MissingFolderOrFileIsAnError) {
  const std::string folder = KEYSKETCH_SOURCE_DIR "/no-such-folder";
  Result<std::vector<MocapMap>> maps = ReadMocapMaps(folder);
  ASSERT_FALSE(maps.ok());
  EXPECT_EQ(maps.error().rfind(folder + ": cannot list joint maps", 0), 0u) << maps.error();
  Result<MocapMap> map = ReadMocapMap(folder + "/x.json");
  ASSERT_FALSE(map.ok());
  EXPECT_EQ(map.error(), folder + "/x.json: cannot open the file");
}

// ---- Choosing a map.

TEST(SelectMocapMap, TellsCmuAsfAndHahneApart) {
  Result<std::vector<MocapMap>> maps = ShippedMaps();
  ASSERT_TRUE(maps.ok()) << maps.error();
  for (const MocapMap& map : *maps) {
    // A clip with exactly one convention's joints picks that convention, whatever the others share with it
    // (Hahne also has joints named lhand and rhand, like the CMU ASF names).
    std::vector<std::string> names = SourceJoints(map);
    names.insert(names.begin(), "Root");
    if (map.name == "cmu-hahne") names.insert(names.end(), {"lhand", "rhand", "LHipJoint", "lowerback"});
    Result<MocapMap> chosen = SelectMocapMap(*maps, FlatClip(names), map.name + ".bvh");
    ASSERT_TRUE(chosen.ok()) << chosen.error();
    EXPECT_EQ(chosen->name, map.name);
  }
}

TEST(SelectMocapMap, NamesMustMatchExactlyAndEndSitesDoNotCount) {
  Result<std::vector<MocapMap>> maps = ShippedMaps();
  ASSERT_TRUE(maps.ok()) << maps.error();
  std::vector<std::string> names = SourceJoints(*FindMap(*maps, "cmu-hahne"));
  std::transform(names.front().begin(), names.front().end(), names.front().begin(), ::tolower);  // "head"
  Result<MocapMap> chosen = SelectMocapMap(*maps, FlatClip(names), "lowercase.bvh");
  EXPECT_FALSE(chosen.ok());

  BvhClip clip = FlatClip(SourceJoints(*FindMap(*maps, "bandai")));
  clip.joints.back().end_site = true;  // Foot_R as an End Site is no joint.
  clip.joints.back().channels.clear();
  chosen = SelectMocapMap(*maps, clip, "end_site.bvh");
  ASSERT_FALSE(chosen.ok());
  EXPECT_NE(chosen.error().find("nearest is bandai, which lacks Foot_R"), std::string::npos) << chosen.error();
}

TEST(SelectMocapMap, PrefersTheMapWithMoreJointsAndRejectsTies) {
  MocapMap small{"small", "human", 1, 'Y', NonRootTranslation::kReplaceOffset, {{"pelvis", "A"}, {"head", "B"}}};
  MocapMap large = small;
  large.name = "large";
  large.joints.push_back({"neck", "C"});
  const BvhClip clip = FlatClip({"A", "B", "C"});
  Result<MocapMap> chosen = SelectMocapMap({small, large}, clip, "abc.bvh");
  ASSERT_TRUE(chosen.ok()) << chosen.error();
  EXPECT_EQ(chosen->name, "large");

  MocapMap twin = large;
  twin.name = "twin";
  chosen = SelectMocapMap({small, large, twin}, clip, "abc.bvh");
  ASSERT_FALSE(chosen.ok());
  EXPECT_EQ(chosen.error(),
            "abc.bvh: joint maps large and twin both fit this skeleton with as many joints; make their joint names "
            "tell the conventions apart");
}

TEST(SelectMocapMap, UnknownSkeletonNamesTheClipItsJointsAndTheNearestMap) {
  Result<std::vector<MocapMap>> maps = ShippedMaps();
  ASSERT_TRUE(maps.ok()) << maps.error();
  const BvhClip clip = FlatClip({"Root", "Pelvis", "Spine", "Neck", "Head", "LeftArm", "LeftForeArm", "LeftHand"});
  Result<MocapMap> chosen = SelectMocapMap(*maps, clip, "mixamo.bvh");
  ASSERT_FALSE(chosen.ok());
  EXPECT_EQ(chosen.error(),
            "mixamo.bvh: no joint map fits skeleton (Root, Pelvis, Spine, Neck, Head, LeftArm, ...; 8 joints); "
            "nearest is meta, which lacks Hips, RightArm, RightForeArm, RightHand, ...");
}

// ---- Units and axes.

TEST(MetresYUpFromFile, ScalesAndTurnsZUpIntoYUpWithoutMirroring) {
  MocapMap z_up{"z", "human", 0.0254, 'Z', NonRootTranslation::kReplaceOffset, {}};
  const Eigen::Vector3d p = MetresYUpFromFile(z_up, {1, 2, 3});
  EXPECT_LT((p - Eigen::Vector3d(0.0254, 0.0762, -0.0508)).norm(), 1e-15);
  // A rotation keeps cross products: x × y = z before and after.
  z_up.metres_per_unit = 1;
  const Eigen::Vector3d x = MetresYUpFromFile(z_up, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d y = MetresYUpFromFile(z_up, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d z = MetresYUpFromFile(z_up, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(x.cross(y), z);
  EXPECT_EQ(z, Eigen::Vector3d::UnitY());  // File up is up.

  const MocapMap y_up{"y", "human", 0.01, 'Y', NonRootTranslation::kReplaceOffset, {}};
  EXPECT_LT((MetresYUpFromFile(y_up, {1, 2, 3}) - Eigen::Vector3d(0.01, 0.02, 0.03)).norm(), 1e-15);
}

TEST(MapFrame, ReturnsTemplateJointsInTheOrderAsked) {
  const MocapMap map{"m", "human", 0.5, 'Z', NonRootTranslation::kReplaceOffset, {{"pelvis", "A"}, {"head", "B"}}};
  BvhClip clip = FlatClip({"A", "B"});  // B sits at offset (1, 0, 0) from A.
  clip.motion(0, 2) = 4;                // The root's Zposition: 4 units up.
  Result<std::vector<Eigen::Vector3d>> p = MapFrame(clip, map, 0, {"head", "pelvis"});
  ASSERT_TRUE(p.ok()) << p.error();
  ASSERT_EQ(p->size(), 2u);
  EXPECT_EQ((*p)[0], Eigen::Vector3d(0.5, 2, 0));
  EXPECT_EQ((*p)[1], Eigen::Vector3d(0, 2, 0));
}

TEST(MapFrame, ErrorsNameTheMapAndTheJoint) {
  const MocapMap map{"m", "human", 1, 'Y', NonRootTranslation::kReplaceOffset, {{"pelvis", "A"}, {"head", "Z"}}};
  const BvhClip clip = FlatClip({"A", "B"});
  Result<std::vector<Eigen::Vector3d>> p = MapFrame(clip, map, 0, {"pelvis", "neck"});
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error(), "joint map m has no source joint for template joint 'neck'");
  p = MapFrame(clip, map, 0, {"head"});
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error(), "joint map m: the clip has no joint 'Z' (for template joint 'head')");
  p = MapFrame(clip, map, 1, {"pelvis"});
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error(), "joint map m: frame 1 is out of range (the clip has 1 frames)");
}

// ---- Every shared clip, mapped onto the human template.

#define SKIP_WITHOUT_SHARED_MOCAP()                                                                           \
  if (!std::filesystem::is_directory(kMocapDir)) {                                                            \
    GTEST_SKIP() << "shared motion capture not found at " << kMocapDir << " (set KEYSKETCH_SHARED_DATA_DIR)"; \
  }

std::vector<std::string> SharedClips() {  // Relative to kMocapDir, sorted.
  std::vector<std::string> clips;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(kMocapDir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".bvh") {
      clips.push_back(std::filesystem::relative(entry.path(), kMocapDir).generic_string());
    }
  }
  std::sort(clips.begin(), clips.end());
  return clips;
}

std::string ExpectedMap(const std::string& clip) {
  if (clip.starts_with("bandai/")) return "bandai";
  if (clip.starts_with("meta/")) return "meta";
  if (clip.starts_with("cmu/cmu135_")) return "cmu-asf";
  return "cmu-hahne";  // cmu14_14, cmu131_01.
}

// Toe joints (not in the template) per convention, left then right: they show which way the feet point.
const std::map<std::string, std::pair<std::string, std::string>> kToes = {
    {"cmu-asf", {"ltoes", "rtoes"}},
    {"cmu-hahne", {"LeftToe", "RightToe"}},
    {"meta", {"LeftToeBase", "RightToeBase"}},
    {"bandai", {"Toes_L", "Toes_R"}},
};

// One clip mapped onto the template, every frame, plus toes in the same axes.
struct MappedClip {
  std::string name;
  MocapMap map;
  std::vector<std::vector<Eigen::Vector3d>> frames;               // [frame][Human]
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> toes;  // [frame] left, right; metres, Y up.
};

std::vector<MappedClip> MapAllSharedClips() {
  std::vector<MappedClip> mapped;
  Result<std::vector<MocapMap>> maps = ShippedMaps();
  EXPECT_TRUE(maps.ok()) << maps.error();
  if (!maps.ok()) return mapped;
  for (const std::string& name : SharedClips()) {
    Result<BvhClip> clip = ReadBvh(std::string(kMocapDir) + "/" + name);
    EXPECT_TRUE(clip.ok()) << clip.error();
    if (!clip.ok()) continue;
    Result<MocapMap> map = SelectMocapMap(*maps, *clip, name);
    EXPECT_TRUE(map.ok()) << map.error();
    if (!map.ok()) continue;
    MappedClip m{name, *map, {}, {}};
    int left_toe = -1;
    int right_toe = -1;
    for (size_t j = 0; j < clip->joints.size(); ++j) {
      if (clip->joints[j].name == kToes.at(map->name).first) left_toe = static_cast<int>(j);
      if (clip->joints[j].name == kToes.at(map->name).second) right_toe = static_cast<int>(j);
    }
    EXPECT_GE(left_toe, 0) << name;
    EXPECT_GE(right_toe, 0) << name;
    if (left_toe < 0 || right_toe < 0) continue;
    for (int frame = 0; frame < clip->frame_count(); ++frame) {
      Result<std::vector<Eigen::Vector3d>> p = MapFrame(*clip, *map, frame, kHumanJoints);
      EXPECT_TRUE(p.ok()) << p.error();
      if (!p.ok()) break;
      m.frames.push_back(std::move(*p));
      const std::vector<Eigen::Vector3d> file = BvhWorldPositions(*clip, frame, map->non_root);
      m.toes.emplace_back(MetresYUpFromFile(*map, file[left_toe]), MetresYUpFromFile(*map, file[right_toe]));
    }
    mapped.push_back(std::move(m));
  }
  return mapped;
}

// Mapping every frame of every clip takes a moment; do it once for all tests below.
const std::vector<MappedClip>& AllMapped() {
  static const std::vector<MappedClip> kMapped = MapAllSharedClips();
  return kMapped;
}

// The horizontal direction the figure faces, from its hips alone: (l_hip − r_hip) × up. For a figure facing +Z
// with its left at +X this is +Z.
Eigen::Vector3d Forward(const std::vector<Eigen::Vector3d>& p) {
  Eigen::Vector3d forward = (p[kLHip] - p[kRHip]).cross(Eigen::Vector3d::UnitY());
  forward.y() = 0;
  return forward.normalized();
}

TEST(SharedMocap, EveryClipFitsExactlyOneMapTheExpectedOne) {
  SKIP_WITHOUT_SHARED_MOCAP();
  Result<std::vector<MocapMap>> maps = ShippedMaps();
  ASSERT_TRUE(maps.ok()) << maps.error();
  const std::vector<std::string> clips = SharedClips();
  EXPECT_EQ(clips.size(), 28u);
  for (const std::string& name : clips) {
    Result<BvhClip> clip = ReadBvh(std::string(kMocapDir) + "/" + name);
    ASSERT_TRUE(clip.ok()) << clip.error();
    Result<MocapMap> chosen = SelectMocapMap(*maps, *clip, name);
    ASSERT_TRUE(chosen.ok()) << chosen.error();
    EXPECT_EQ(chosen->name, ExpectedMap(name)) << name;
    int fitting = 0;
    for (const MocapMap& map : *maps) fitting += SelectMocapMap({map}, *clip, name).ok() ? 1 : 0;
    EXPECT_EQ(fitting, 1) << name << ": the conventions must not overlap";
  }
}

TEST(SharedMocap, UpIsUp) {
  SKIP_WITHOUT_SHARED_MOCAP();
  ASSERT_EQ(AllMapped().size(), 28u);
  for (const MappedClip& clip : AllMapped()) {
    int head_up = 0;
    int neck_up = 0;
    for (const auto& p : clip.frames) {
      head_up += p[kHead].y() > p[kPelvis].y() ? 1 : 0;
      neck_up += p[kNeck].y() > p[kPelvis].y() ? 1 : 0;
    }
    const double frames = static_cast<double>(clip.frames.size());
    EXPECT_GE(head_up / frames, 0.95) << clip.name << ": head above pelvis";
    EXPECT_GE(neck_up / frames, 0.95) << clip.name << ": neck above pelvis";
  }
}

// Left is the figure's left: the forward direction from the hips, (l_hip − r_hip) × up, must agree with the way the
// knees bend and the feet point. A mirrored conversion or swapped labels turn the hips' forward round but not the
// feet, so this fails for them.
TEST(SharedMocap, LeftIsLeftKneesAndToesPointForward) {
  SKIP_WITHOUT_SHARED_MOCAP();
  ASSERT_EQ(AllMapped().size(), 28u);
  for (const MappedClip& clip : AllMapped()) {
    SCOPED_TRACE(clip.name);
    double lowest_ankle = 1e9;
    for (const auto& p : clip.frames) lowest_ankle = std::min({lowest_ankle, p[kLAnkle].y(), p[kRAnkle].y()});

    int knees_bent = 0, knees_forward = 0, feet_down = 0, toes_forward = 0;
    for (size_t f = 0; f < clip.frames.size(); ++f) {
      const auto& p = clip.frames[f];
      const Eigen::Vector3d forward = Forward(p);
      for (const auto& [hip, knee, ankle, toe] : {std::tuple{kLHip, kLKnee, kLAnkle, clip.toes[f].first},
                                                  std::tuple{kRHip, kRKnee, kRAnkle, clip.toes[f].second}}) {
        // The knee's offset from the hip–ankle line: knees bend forward.
        const Eigen::Vector3d axis = (p[ankle] - p[hip]).normalized();
        Eigen::Vector3d bend = p[knee] - p[hip];
        bend -= bend.dot(axis) * axis;
        if (bend.norm() > 0.03) {
          ++knees_bent;
          knees_forward += bend.dot(forward) > 0 ? 1 : 0;
        }
        // Toes point forward while the foot is on the ground (in a run's swing phase they point back or down).
        Eigen::Vector3d foot = toe - p[ankle];
        foot.y() = 0;
        if (p[ankle].y() < lowest_ankle + 0.05 && foot.norm() > 0.02) {
          ++feet_down;
          toes_forward += foot.dot(forward) > 0 ? 1 : 0;
        }
      }
    }
    EXPECT_GE(knees_bent + feet_down, 20) << "too few bent knees and planted feet to tell forward";
    if (knees_bent >= 10) {
      EXPECT_GE(knees_forward, 0.9 * knees_bent) << knees_forward << "/" << knees_bent << " knees bend forward";
    }
    if (feet_down >= 10) {
      EXPECT_GE(toes_forward, 0.95 * feet_down) << toes_forward << "/" << feet_down << " planted toes point forward";
    }
  }
}

// Which way each convention faces at its first frame (facts, for whoever sets up views): Hahne and Bandai face +Z
// (towards a front-view camera), cmu135 faces +X, Meta faces −Z. Bandai walk-left starts facing +X.
TEST(SharedMocap, FirstFrameFacingPerConvention) {
  SKIP_WITHOUT_SHARED_MOCAP();
  ASSERT_EQ(AllMapped().size(), 28u);
  const std::map<std::string, Eigen::Vector3d> facing = {{"bandai", Eigen::Vector3d::UnitZ()},
                                                         {"cmu-hahne", Eigen::Vector3d::UnitZ()},
                                                         {"cmu-asf", Eigen::Vector3d::UnitX()},
                                                         {"meta", -Eigen::Vector3d::UnitZ()}};
  for (const MappedClip& clip : AllMapped()) {
    const Eigen::Vector3d expected =
        clip.name == "bandai/dataset-1_walk-left_normal_001.bvh" ? Eigen::Vector3d::UnitX() : facing.at(clip.map.name);
    const Eigen::Vector3d forward = Forward(clip.frames.front());
    EXPECT_GT(forward.dot(expected), 0.8) << clip.name << " faces " << forward.transpose();
  }
}

TEST(SharedMocap, BoneLengthsArePlausible) {
  SKIP_WITHOUT_SHARED_MOCAP();
  ASSERT_EQ(AllMapped().size(), 28u);
  for (const MappedClip& clip : AllMapped()) {
    SCOPED_TRACE(clip.name);
    // Mean length of each template bone over the clip, and the spread of the limb bones, which are single BVH
    // bones and so must be rigid (this also checks each convention's non-root translation rule).
    std::vector<double> mean(kHumanBones.size(), 0.0);
    std::vector<double> shortest(kHumanBones.size(), 1e9);
    std::vector<double> longest(kHumanBones.size(), 0.0);
    for (const auto& p : clip.frames) {
      for (size_t b = 0; b < kHumanBones.size(); ++b) {
        const double length = (p[kHumanBones[b].child] - p[kHumanBones[b].parent]).norm();
        mean[b] += length / static_cast<double>(clip.frames.size());
        shortest[b] = std::min(shortest[b], length);
        longest[b] = std::max(longest[b], length);
      }
    }
    auto length = [&](Human parent, Human child) {
      for (size_t b = 0; b < kHumanBones.size(); ++b) {
        if (kHumanBones[b].parent == parent && kHumanBones[b].child == child) return mean[b];
      }
      ADD_FAILURE() << "no bone " << parent << "→" << child;
      return 0.0;
    };
    // Ankle to head along the skeleton: about 85% of standing height (it misses the foot and the top of the head),
    // so 0.75–1.9 m covers the ≈1.0–1.1 m children of most Meta takes up to tall adults.
    const double thigh = (length(kLHip, kLKnee) + length(kRHip, kRKnee)) / 2;
    const double shin = (length(kLKnee, kLAnkle) + length(kRKnee, kRAnkle)) / 2;
    const double upper_arm = (length(kLShoulder, kLElbow) + length(kRShoulder, kRElbow)) / 2;
    const double forearm = (length(kLElbow, kLWrist) + length(kRElbow, kRWrist)) / 2;
    const double chain = shin + thigh + length(kPelvis, kLHip) + length(kPelvis, kNeck) + length(kNeck, kHead);
    EXPECT_GT(chain, 0.75);
    EXPECT_LT(chain, 1.9);
    EXPECT_GT(thigh, 0.2);
    EXPECT_LT(thigh, 0.6);
    // Proportions rather than sizes, so children and adults pass alike. Meta wave_hello's figure has thigh/shin 1.31;
    // Hahne's CMU skeletons have long upper arms (cmu14_14: 1.53).
    EXPECT_GT(thigh / shin, 0.8);
    EXPECT_LT(thigh / shin, 1.35);
    EXPECT_GT(upper_arm / forearm, 0.8);
    EXPECT_LT(upper_arm / forearm, 1.6);
    for (size_t b = 0; b < kHumanBones.size(); ++b) {
      const std::string bone = kHumanJoints[kHumanBones[b].parent] + "→" + kHumanJoints[kHumanBones[b].child];
      EXPECT_GT(mean[b] / chain, 0.03) << bone;
      EXPECT_LT(mean[b] / chain, 0.45) << bone;
    }
    // Left and right match: single BVH bones within 10%; neck→shoulder spans the clavicle and the chest, so a
    // shrug changes one side (bandai respond: 11%).
    for (size_t b = 0; b < kHumanBones.size(); ++b) {
      const std::string& child = kHumanJoints[kHumanBones[b].child];
      if (!child.starts_with("l_")) continue;
      const double tolerance = kHumanBones[b].parent == kNeck ? 0.25 : 0.1;
      for (size_t r = 0; r < kHumanBones.size(); ++r) {
        if (kHumanJoints[kHumanBones[r].child] != "r_" + child.substr(2)) continue;
        EXPECT_LT(std::abs(mean[b] - mean[r]) / std::max(mean[b], mean[r]), tolerance) << child << " vs its mirror";
      }
    }
    // Limb bones and the pelvis-to-hip bones are one BVH bone each: their length must not change with the pose.
    for (size_t b = 0; b < kHumanBones.size(); ++b) {
      const Human parent = kHumanBones[b].parent;
      if (parent == kNeck || (parent == kPelvis && kHumanBones[b].child == kNeck)) continue;  // Span several joints.
      EXPECT_LT(longest[b] - shortest[b], 1e-4)
          << kHumanJoints[parent] << "→" << kHumanJoints[kHumanBones[b].child] << " changes length";
    }
  }
}

// cmu135's thorax and head carry world-space positions in their position channels (README): read as local
// translations they throw the head metres away, which is why its map ignores non-root translation.
TEST(SharedMocap, Cmu135NeedsNonRootPositionsIgnored) {
  SKIP_WITHOUT_SHARED_MOCAP();
  Result<BvhClip> clip = ReadBvh(std::string(kMocapDir) + "/cmu/cmu135_frontkick.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();
  Result<std::vector<MocapMap>> maps = ShippedMaps();
  ASSERT_TRUE(maps.ok()) << maps.error();
  MocapMap map = *FindMap(*maps, "cmu-asf");
  Result<std::vector<Eigen::Vector3d>> ignored = MapFrame(*clip, map, 0, {"neck", "head"});
  map.non_root = NonRootTranslation::kReplaceOffset;
  Result<std::vector<Eigen::Vector3d>> replaced = MapFrame(*clip, map, 0, {"neck", "head"});
  ASSERT_TRUE(ignored.ok() && replaced.ok());
  EXPECT_LT(((*ignored)[1] - (*ignored)[0]).norm(), 0.15);
  EXPECT_GT(((*replaced)[1] - (*replaced)[0]).norm(), 1.0);
}

// Bandai's non-root position channels equal the OFFSET except Hips', which carry the walk (README); so replacing
// offsets is right and only Hips moves the figure.
TEST(SharedMocap, BandaiPositionChannelsEqualOffsetsExceptHips) {
  SKIP_WITHOUT_SHARED_MOCAP();
  for (const std::string& name : SharedClips()) {
    if (!name.starts_with("bandai/")) continue;
    Result<BvhClip> clip = ReadBvh(std::string(kMocapDir) + "/" + name);
    ASSERT_TRUE(clip.ok()) << clip.error();
    for (const BvhJoint& joint : clip->joints) {
      if (joint.parent < 0 || joint.end_site || joint.name == "Hips") continue;
      ASSERT_EQ(joint.channels.size(), 6u) << joint.name;
      ASSERT_EQ(joint.channels[0], BvhChannel::kXposition);
      ASSERT_EQ(joint.channels[1], BvhChannel::kYposition);
      ASSERT_EQ(joint.channels[2], BvhChannel::kZposition);
      for (int frame = 0; frame < clip->frame_count(); ++frame) {
        for (int axis = 0; axis < 3; ++axis) {
          ASSERT_NEAR(clip->motion(frame, joint.first_channel + axis), joint.offset[axis], 1e-4)
              << name << " " << joint.name << " frame " << frame;
        }
      }
    }
  }
}

}  // namespace
}  // namespace keysketch::io
