// BVH reading: a tokenizer that tracks line numbers, a recursive-descent parser for the hierarchy, a line-by-line
// reader for the motion (one frame per line), and forward kinematics. The writer is bvh_write.cc.
//
// Translation rule (as Blender's importer and exporter do): a position channel *replaces* the matching OFFSET
// component, it is not added to it. Root OFFSETs are zero in almost every file, so this only matters for files
// like Bandai's, whose non-root `Hips` carries both a non-zero OFFSET and position channels equal to its rest value.
#include "keysketch/io/bvh.h"
#include "keysketch/core/check.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <string_view>
#include <system_error>

#include "bvh_lexer.h"
#include "keysketch/core/limits.h"
#include "keysketch/io/message_text.h"
#include "keysketch/io/read_file.h"

namespace keysketch::io {
namespace {

using bvh::Lexer;
using bvh::Token;

// Limits that keep hostile or corrupt input from exhausting memory or the stack (keysketch/core/limits.h).
constexpr int kMaxJoints = kMaxBvhJoints;
constexpr long long kMaxMotionValues = kMaxBvhMotionValues;
constexpr std::int64_t kMaxFileBytes = kMaxBvhFileBytes;
constexpr size_t kMaxNameLength = kMaxBvhNameLength;

enum class NumberStatus { kOk, kNotANumber, kNotFinite };

NumberStatus ParseNumber(std::string_view text, double* value) {
  // from_chars rejects a leading '+', which some writers emit.
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  const char* const end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  if (ptr != end || ec == std::errc::invalid_argument) return NumberStatus::kNotANumber;
  if (ec == std::errc::result_out_of_range) {
    // Over- or underflow; strtod tells which (underflow gives a finite, tiny value).
    *value = std::strtod(std::string(text).c_str(), nullptr);
  }
  return std::isfinite(*value) ? NumberStatus::kOk : NumberStatus::kNotFinite;
}

std::optional<BvhChannel> ChannelFromName(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, BvhChannel>, 6> kNames = {{
      {"xposition", BvhChannel::kXposition},
      {"yposition", BvhChannel::kYposition},
      {"zposition", BvhChannel::kZposition},
      {"xrotation", BvhChannel::kXrotation},
      {"yrotation", BvhChannel::kYrotation},
      {"zrotation", BvhChannel::kZrotation},
  }};
  if (name.size() != 9) return std::nullopt;
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const auto& [n, channel] : kNames) {
    if (lower == n) return channel;
  }
  return std::nullopt;
}

// Words that end a CHANNELS list early; seeing one means the count was larger than the list.
bool IsStructureWord(std::string_view word) {
  return word.empty() || word == "{" || word == "}" || word == "JOINT" || word == "End" || word == "ROOT" ||
         word == "OFFSET" || word == "CHANNELS" || word == "MOTION";
}

// A token quoted for a message as every message quotes (io/message_text.h): cut short, control bytes escaped.
std::string Quoted(const Token& token) {
  if (token.end()) return "end of file (truncated file?)";
  return QuoteForMessage(token.text);
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& name) : lexer_(text), name_(name) {}

  Result<BvhClip> Parse() {
    Token token = lexer_.Next();
    if (token.end()) return Fail(1, "empty file");
    if (token.text != "HIERARCHY") return Fail(token.line, "expected HIERARCHY at the start, found " + Quoted(token));
    token = lexer_.Next();
    if (token.text != "ROOT") return Fail(token.line, "expected ROOT after HIERARCHY, found " + Quoted(token));
    if (Status status = ParseJoint(token, /*parent=*/-1, /*end_site=*/false); !status) return Error{status.error()};

    token = lexer_.Next();
    if (token.text == "ROOT") return Fail(token.line, "second ROOT: only one skeleton per file is supported");
    if (token.text != "MOTION") {
      return Fail(token.line, "expected MOTION after the hierarchy, found " + Quoted(token));
    }
    if (Status status = ParseMotion(); !status) return Error{status.error()};
    return std::move(clip_);
  }

 private:
  Error Fail(int line, const std::string& reason) const {
    return Error{name_ + ":" + std::to_string(line) + ": " + reason};
  }

  // "JOINT LeftArm" for messages.
  std::string Describe(int joint) const {
    const BvhJoint& j = clip_.joints[joint];
    if (j.end_site) return "End Site of " + ForMessage(clip_.joints[j.parent].name);
    return std::string(j.parent < 0 ? "ROOT " : "JOINT ") + ForMessage(j.name);
  }

  // Parses one ROOT, JOINT or End Site from its keyword (already read) to its closing brace.
  Status ParseJoint(const Token& keyword, int parent, bool end_site) {
    if (static_cast<int>(clip_.joints.size()) >= kMaxJoints) {
      return Fail(keyword.line, "more than " + std::to_string(kMaxJoints) + " joints");
    }
    BvhJoint joint;
    joint.parent = parent;
    joint.end_site = end_site;
    if (end_site) {
      joint.name = clip_.joints[parent].name + "_end";
    } else if (Status name = ParseName(keyword, &joint.name); !name) {
      return name;
    }
    const int index = static_cast<int>(clip_.joints.size());
    clip_.joints.push_back(std::move(joint));
    const std::string what = Describe(index);

    // One token and one status for the whole frame (see below).
    Token token = lexer_.Next();
    if (token.text != "{") return Fail(token.line, "expected '{' after " + what + ", found " + Quoted(token));
    if (Status offset = ParseOffset(index); !offset) return offset;
    if (end_site) {
      token = lexer_.Next();
      if (token.text != "}") return Fail(token.line, "expected '}' to close " + what + ", found " + Quoted(token));
      return Status::Ok();
    }
    if (Status status = ParseChannels(index); !status) return status;
    // The children, up to the closing brace. In this frame, not a function of its own: a hierarchy may nest
    // kMaxJoints deep, and every frame on the recursion counts (the sanitizer build's most of all).
    for (;;) {
      token = lexer_.Next();
      if (token.text == "}") return Status::Ok();
      if (token.text == "JOINT") {
        if (Status status = ParseJoint(token, index, /*end_site=*/false); !status) return status;
      } else if (token.text == "End") {
        token = lexer_.Next();
        if (token.text != "Site") return Fail(token.line, "expected 'Site' after 'End', found " + Quoted(token));
        if (Status status = ParseJoint(token, index, /*end_site=*/true); !status) return status;
      } else if (token.end()) {
        return Fail(token.line, "unexpected end of file in " + what + " (missing '}'? truncated file?)");
      } else {
        return Fail(token.line, "expected JOINT, End Site or '}' in " + what + ", found " + Quoted(token) +
                                    (token.text == "MOTION" ? " (missing '}'?)" : ""));
      }
    }
  }

  // A joint's name: the rest of the line (some exporters put spaces in names), up to a '{' on the same line.
  Status ParseName(const Token& keyword, std::string* name) {
    while (!lexer_.AtLineEnd() && lexer_.Peek().text != "{") {
      if (!name->empty()) *name += ' ';
      *name += lexer_.Next().text;
    }
    if (name->empty()) return Fail(keyword.line, "expected a name after " + ForMessage(keyword.text));
    // Names appear in every later message about the joint; a binary blob must not.
    if (name->size() > kMaxNameLength) {
      return Fail(keyword.line, "joint name longer than " + std::to_string(kMaxNameLength) + " characters");
    }
    return Status::Ok();
  }

  Status ParseOffset(int index) {
    const std::string what = Describe(index);
    Token token = lexer_.Next();
    if (token.text != "OFFSET") return Fail(token.line, "expected OFFSET in " + what + ", found " + Quoted(token));
    const int offset_line = token.line;
    for (int axis = 0; axis < 3; ++axis) {
      token = lexer_.Next();
      double value = 0;
      const NumberStatus status = ParseNumber(token.text, &value);
      if (status == NumberStatus::kNotFinite) {
        return Fail(token.line, "OFFSET of " + what + ": " + Quoted(token) + " is not a finite number");
      }
      if (status != NumberStatus::kOk) {
        return Fail(offset_line, "OFFSET of " + what + " needs 3 numbers, found " + Quoted(token));
      }
      clip_.joints[index].offset[axis] = value;
    }
    return Status::Ok();
  }

  Status ParseChannels(int index) {
    const std::string what = Describe(index);
    Token token = lexer_.Next();
    if (token.text != "CHANNELS") return Fail(token.line, "expected CHANNELS in " + what + ", found " + Quoted(token));
    const int line = token.line;
    token = lexer_.Next();
    int count = -1;
    const auto [ptr, ec] = std::from_chars(token.text.data(), token.text.data() + token.text.size(), count);
    if (ec != std::errc() || ptr != token.text.data() + token.text.size() || count < 0 || count > 6) {
      return Fail(token.line, "CHANNELS of " + what + " must start with a count from 0 to 6, found " + Quoted(token));
    }
    BvhJoint& joint = clip_.joints[index];
    joint.first_channel = channel_count_;
    for (int k = 0; k < count; ++k) {
      token = lexer_.Peek();
      const std::optional<BvhChannel> channel = ChannelFromName(token.text);
      if (!channel) {
        if (IsStructureWord(token.text)) {
          return Fail(line,
                      "CHANNELS of " + what + " says " + std::to_string(count) + " but lists " + std::to_string(k));
        }
        return Fail(token.line, "unknown channel " + Quoted(token) + " in " + what);
      }
      lexer_.Next();
      if (std::find(joint.channels.begin(), joint.channels.end(), *channel) != joint.channels.end()) {
        return Fail(token.line, "channel " + Quoted(token) + " appears twice in " + what);
      }
      joint.channels.push_back(*channel);
    }
    if (ChannelFromName(lexer_.Peek().text)) {
      return Fail(line, "CHANNELS of " + what + " says " + std::to_string(count) + " but lists more");
    }
    channel_count_ += count;
    return Status::Ok();
  }

  // Reads the token after a label such as "Frames:", also when glued to it ("Frames:12").
  Token ValueAfterLabel(const Token& label, std::string_view expected) {
    if (label.text.size() > expected.size()) return Token{label.text.substr(expected.size()), label.line};
    return lexer_.Next();
  }

  Status ParseMotion() {
    long long frames = -1;
    if (Status count = ParseFrameCount(&frames); !count) return count;
    if (Status time = ParseFrameTime(); !time) return time;
    return ParseFrames(frames);
  }

  Status ParseFrameCount(long long* frames_out) {
    Token token = lexer_.Next();
    if (!token.text.starts_with("Frames:")) {
      return Fail(token.line, "expected 'Frames:' after MOTION, found " + Quoted(token));
    }
    token = ValueAfterLabel(token, "Frames:");
    long long frames = -1;
    const auto [ptr, ec] = std::from_chars(token.text.data(), token.text.data() + token.text.size(), frames);
    if (ec != std::errc() || ptr != token.text.data() + token.text.size() || frames < 0) {
      return Fail(token.line, "Frames: expected a whole number of frames, found " + Quoted(token));
    }
    if (channel_count_ == 0) return Fail(token.line, "no joint has channels, so there is no motion to read");
    if (frames > kMaxMotionValues / channel_count_) {
      return Fail(token.line, "Frames: " + std::to_string(frames) + " frames of " + std::to_string(channel_count_) +
                                  " channels is more than the limit of " + std::to_string(kMaxMotionValues) +
                                  " motion values");
    }
    *frames_out = frames;
    return Status::Ok();
  }

  Status ParseFrameTime() {
    Token token = lexer_.Next();
    const Token time = lexer_.Next();
    if (token.text != "Frame" || !time.text.starts_with("Time:")) {
      return Fail(token.line, "expected 'Frame Time:' after the Frames line, found " + Quoted(token));
    }
    token = ValueAfterLabel(time, "Time:");
    double frame_time = 0;
    if (ParseNumber(token.text, &frame_time) != NumberStatus::kOk || frame_time <= 0) {
      return Fail(token.line, "Frame Time: expected a positive number of seconds, found " + Quoted(token));
    }
    clip_.frame_time_s = frame_time;
    if (!lexer_.AtLineEnd()) {
      const Token extra = lexer_.Next();
      return Fail(extra.line, "unexpected " + Quoted(extra) + " after Frame Time (frames start on the next line)");
    }
    return Status::Ok();
  }

  Status ParseFrames(long long frames) {
    // One frame per line; values are collected first so a file that lies about its length allocates nothing big.
    std::vector<double> values;
    for (long long frame = 0; frame < frames; ++frame) {
      if (!lexer_.SkipToToken()) {
        return Fail(lexer_.last_line(), "truncated file: 'Frames: " + std::to_string(frames) + "' but only " +
                                            std::to_string(frame) + " frame lines");
      }
      const int line = lexer_.line();
      int count = 0;
      while (!lexer_.AtLineEnd()) {
        const Token token = lexer_.Next();
        double value = 0;
        const NumberStatus status = ParseNumber(token.text, &value);
        if (status == NumberStatus::kNotFinite) {
          return Fail(line, "frame " + std::to_string(frame + 1) + ": " + Quoted(token) + " is not a finite number");
        }
        if (status != NumberStatus::kOk) {
          return Fail(line, "frame " + std::to_string(frame + 1) + ": " + Quoted(token) + " is not a number");
        }
        if (count < channel_count_) values.push_back(value);
        ++count;
      }
      if (count != channel_count_) {
        return Fail(line, "frame " + std::to_string(frame + 1) + " has " + std::to_string(count) +
                              " numbers, expected " + std::to_string(channel_count_) + " (one per channel)");
      }
    }
    if (lexer_.SkipToToken()) {
      return Fail(lexer_.line(), "more frame lines than 'Frames: " + std::to_string(frames) + "'");
    }

    clip_.motion.resize(frames, channel_count_);
    for (long long frame = 0; frame < frames; ++frame) {
      for (int c = 0; c < channel_count_; ++c) clip_.motion(frame, c) = values[frame * channel_count_ + c];
    }
    return Status::Ok();
  }

  Lexer lexer_;
  const std::string& name_;
  BvhClip clip_;
  int channel_count_ = 0;
};

}  // namespace

Result<BvhClip> ReadBvh(const std::string& path) {
  Result<std::string> text = ReadFileBounded(path, kMaxFileBytes);
  if (!text) return Error{text.error()};
  return ParseBvh(*text, path);
}

Result<BvhClip> ParseBvh(const std::string& text, const std::string& name) { return Parser(text, name).Parse(); }

std::vector<Eigen::Vector3d> BvhWorldPositions(const BvhClip& clip, int frame, NonRootTranslation non_root) {
  KS_CHECK(frame >= 0 && frame < clip.frame_count(), "a frame outside the clip");
  const size_t n = clip.joints.size();
  std::vector<Eigen::Isometry3d> world_from_joint(n);
  std::vector<Eigen::Vector3d> positions(n);
  for (size_t j = 0; j < n; ++j) {
    const BvhJoint& joint = clip.joints[j];
    KS_CHECK(joint.parent < static_cast<int>(j), "a joint before its parent");
    KS_CHECK(joint.first_channel + static_cast<Eigen::Index>(joint.channels.size()) <= clip.motion.cols(),
             "a joint's channels past the motion's columns");
    const bool use_positions = joint.parent < 0 || non_root == NonRootTranslation::kReplaceOffset;
    Eigen::Vector3d parent_from_joint_translation = joint.offset;
    Eigen::Matrix3d parent_from_joint_rotation = Eigen::Matrix3d::Identity();
    for (size_t k = 0; k < joint.channels.size(); ++k) {
      const double value = clip.motion(frame, joint.first_channel + static_cast<Eigen::Index>(k));
      const double radians = value * (std::numbers::pi / 180.0);
      switch (joint.channels[k]) {
        case BvhChannel::kXposition:
          if (use_positions) parent_from_joint_translation.x() = value;
          break;
        case BvhChannel::kYposition:
          if (use_positions) parent_from_joint_translation.y() = value;
          break;
        case BvhChannel::kZposition:
          if (use_positions) parent_from_joint_translation.z() = value;
          break;
        // Channels listed first are applied outermost: "Z X Y" gives Rz·Rx·Ry.
        case BvhChannel::kXrotation:
          parent_from_joint_rotation *= Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitX()).toRotationMatrix();
          break;
        case BvhChannel::kYrotation:
          parent_from_joint_rotation *= Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitY()).toRotationMatrix();
          break;
        case BvhChannel::kZrotation:
          parent_from_joint_rotation *= Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitZ()).toRotationMatrix();
          break;
      }
    }
    Eigen::Isometry3d parent_from_joint = Eigen::Isometry3d::Identity();
    parent_from_joint.linear() = parent_from_joint_rotation;
    parent_from_joint.translation() = parent_from_joint_translation;
    world_from_joint[j] = joint.parent < 0 ? parent_from_joint : world_from_joint[joint.parent] * parent_from_joint;
    positions[j] = world_from_joint[j].translation();
  }
  return positions;
}

}  // namespace keysketch::io
