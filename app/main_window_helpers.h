// What the MainWindow's files share: conversions between Qt and std strings, the window's constants, and the
// keyframe a figure from a file, a scan or the clipboard becomes.
#pragma once

#include <QString>
#include <string>

#include "keysketch/core/figure.h"
#include "keysketch/io/project_file.h"

namespace keysketch::app {

inline constexpr int kFrameStep = 12;   // a new keyframe comes this many frames after the last
inline constexpr int kSquashMerge = 1;  // slider ticks merge into one undo step
inline constexpr int kMaxRecent = 8;

inline std::string Std(const QString& s) { return s.toStdString(); }
inline QString Q(const std::string& s) { return QString::fromStdString(s); }

// A keyframe at `frame` holding a figure: each bone its own stroke.
io::ProjectKeyframe KeyframeOf(Figure figure, int frame);

}  // namespace keysketch::app
