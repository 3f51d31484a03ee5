// The limits every reader of outside input enforces (docs/limits.md). Each is far above real use and low enough
// that a corrupt or hostile file cannot exhaust memory or time; crossing one is an error naming the file, the
// place and the limit, never a crash. Constants only, so any library may include this header.
#pragma once

#include <cstddef>
#include <cstdint>

namespace keysketch {

// File sizes, checked before a file is read into memory.
inline constexpr std::int64_t kMaxJsonFileBytes = 64LL << 20;    // templates, figures, choices, poses, priors, maps
inline constexpr std::int64_t kMaxBvhFileBytes = 256LL << 20;    // ~10 million motion values with room to spare
inline constexpr std::int64_t kMaxImageFileBytes = 256LL << 20;  // a page image, before it is decoded
inline constexpr std::int64_t kMaxGltfFileBytes = 512LL
                                                  << 20;  // a character (.glb, .gltf) with its meshes and textures
inline constexpr int kMaxGltfPreviewTriangles =
    100000;  // of a character's skinned mesh, drawn in the app; the rest are left out

// Skeletons. A template's joint count bounds every figure that can match it.
inline constexpr int kMaxTemplateJoints = 256;
inline constexpr int kMaxFigureJoints = kMaxTemplateJoints;
// A keyframe being drawn in the app (a project file) may hold stray joints before it is tidied up.
inline constexpr int kMaxDrawnJoints = 4096;

// Keyframes in one sequence: a reconstruct run, a choices file, a poses file, a project, an export.
inline constexpr int kMaxKeyframes = 10'000;
// Frames in an exported animation (the last key's frame number), as BVH stores every frame: room for kMaxKeyframes
// keys at the default 12 frames apart; 2.3 hours at 24 fps.
inline constexpr int kMaxAnimationFrames = 200'000;

// BVH motion capture.
inline constexpr int kMaxBvhJoints = 1000;                    // End Sites included
inline constexpr long long kMaxBvhMotionValues = 10'000'000;  // frames × channels
inline constexpr int kMaxBvhNameLength = 256;                 // characters in a joint's name

// Magnitudes. Each range is wide beyond any drawing or template and narrow enough that every product and square the
// reconstruction, the optimizer and the export form stays a finite double (1e308 once gave null joints, NaN depths
// and "-nan" in a BVH, all with exit status 0).
inline constexpr double kMinBoneLength = 1e-6;  // template units (the bundled templates: 0.1 to 0.6)
inline constexpr double kMaxBoneLength = 1e6;
inline constexpr double kMaxDrawnCoordinate = 1e8;  // pixels, |x| and |y| of a drawn joint (a page's side is < 1e8)
inline constexpr double kMinScale = 1e-6;           // --scale, pixels per template unit
inline constexpr double kMaxScale = 1e12;
inline constexpr double kMaxPoseCoordinate = 1e15;  // |x|, |y|, |z| of a poses file's joint, and of an export's

// Messages: text from a file (a number, a key, a name, a token) is quoted up to this many characters, then "…".
inline constexpr size_t kMaxQuotedChars = 60;
// A whole message line, whatever it quotes: the command line's last guard (cli/main.cc).
inline constexpr size_t kMaxMessageChars = 1000;

// Page images: at most scan::ScanOptions::max_pixels pixels (width × height, 60 million by default), checked by
// the scan reader before processing.

}  // namespace keysketch
