// Writing BVH (keysketch/io/bvh.h): the hierarchy depth first, then one line per frame, every number in the shortest
// text that reads back to the same double.
#include <array>
#include <charconv>
#include <string_view>
#include <system_error>

#include "keysketch/core/check.h"
#include "keysketch/io/bvh.h"

namespace keysketch::io {
namespace {

std::string_view ChannelName(BvhChannel channel) {
  switch (channel) {
    case BvhChannel::kXposition: return "Xposition";
    case BvhChannel::kYposition: return "Yposition";
    case BvhChannel::kZposition: return "Zposition";
    case BvhChannel::kXrotation: return "Xrotation";
    case BvhChannel::kYrotation: return "Yrotation";
    case BvhChannel::kZrotation: return "Zrotation";
  }
  return "?";
}

std::string FormatNumber(double value) {
  // Shortest text that reads back to the same double, so WriteBvh → ParseBvh is exact.
  std::array<char, 32> buffer{};
  const auto [ptr, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  KS_CHECK(ec == std::errc(), "a number too long to format");
  return std::string(buffer.data(), ptr);
}

void WriteJoint(const BvhClip& clip, const std::vector<std::vector<int>>& children, int index, int depth,
                std::vector<int>* channel_columns, std::string* out) {
  const BvhJoint& joint = clip.joints[index];
  const std::string indent(depth, '\t');
  if (joint.end_site) {
    KS_CHECK(children[index].empty() && joint.channels.empty(), "an End Site with children or channels");
    *out += indent + "End Site\n";
  } else {
    *out += indent + (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name + "\n";
  }
  *out += indent + "{\n";
  *out += indent + "\tOFFSET " + FormatNumber(joint.offset.x()) + " " + FormatNumber(joint.offset.y()) + " " +
          FormatNumber(joint.offset.z()) + "\n";
  if (!joint.end_site) {
    *out += indent + "\tCHANNELS " + std::to_string(joint.channels.size());
    for (size_t k = 0; k < joint.channels.size(); ++k) {
      *out += " ";
      *out += ChannelName(joint.channels[k]);
      channel_columns->push_back(joint.first_channel + static_cast<int>(k));
    }
    *out += "\n";
  }
  for (int child : children[index]) WriteJoint(clip, children, child, depth + 1, channel_columns, out);
  *out += indent + "}\n";
}

}  // namespace

std::string WriteBvh(const BvhClip& clip) {
  std::vector<std::vector<int>> children(clip.joints.size());
  std::vector<int> roots;
  for (size_t j = 0; j < clip.joints.size(); ++j) {
    const int parent = clip.joints[j].parent;
    (parent < 0 ? roots : children[parent]).push_back(static_cast<int>(j));
  }
  KS_CHECK(roots.size() == 1, "a hierarchy with other than one root");
  std::string out = "HIERARCHY\n";
  // The motion columns in the order the channels are written, so a clip whose columns are not in file order still
  // reads back with the same values per channel.
  std::vector<int> channel_columns;
  for (int root : roots) WriteJoint(clip, children, root, 0, &channel_columns, &out);
  out += "MOTION\n";
  out += "Frames: " + std::to_string(clip.frame_count()) + "\n";
  out += "Frame Time: " + FormatNumber(clip.frame_time_s) + "\n";
  for (int frame = 0; frame < clip.frame_count(); ++frame) {
    for (size_t k = 0; k < channel_columns.size(); ++k) {
      if (k > 0) out += ' ';
      out += FormatNumber(clip.motion(frame, channel_columns[k]));
    }
    out += '\n';
  }
  return out;
}

}  // namespace keysketch::io
