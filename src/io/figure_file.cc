#include "keysketch/io/figure_file.h"

#include "drawn_joints_json.h"
#include "json_file.h"
#include "keysketch/core/limits.h"

namespace keysketch::io {
namespace {

using nlohmann::json;

bool ReadBones(JsonReader& r, const json& j, Figure* figure) {
  const json* bones = r.Member(j, "", "bones", true);
  if (!bones || !r.Array(*bones, "/bones")) return false;
  for (size_t b = 0; b < bones->size(); ++b) {
    const std::string place = "/bones/" + std::to_string(b);
    const json& e = (*bones)[b];
    if (!r.Array(e, place)) return false;
    if (e.size() != 2) return r.Fail(place, "expected [joint, joint]");
    long long a, c;
    if (!r.Integer(e[0], place + "/0", &a) || !r.Integer(e[1], place + "/1", &c)) return false;
    const long long n = static_cast<long long>(figure->joints_px.size());
    if (a < 0 || a >= n || c < 0 || c >= n) {
      return r.Fail(place, "joint index out of range (the figure has " + std::to_string(n) + " joints)");
    }
    figure->bones.emplace_back(static_cast<int>(a), static_cast<int>(c));
  }
  return true;
}

// The optional image the figure was drawn over and its source: checked, not kept (the figure is its joints).
bool CheckImageAndSource(JsonReader& r, const json& j) {
  if (const json* image = r.Member(j, "", "image", false)) {
    if (!r.Object(*image, "/image") || !r.OnlyKnown(*image, "/image", {"width", "height", "path"})) return false;
    for (const char* key : {"width", "height"}) {
      double size = 0;
      const json* m = r.Member(*image, "/image", key, false);
      if (m && !r.Number(*m, std::string("/image/") + key, &size)) return false;
      if (m && !(size > 0)) return r.Fail(std::string("/image/") + key, "must be a positive number of pixels");
    }
    std::string path;
    const json* m = r.Member(*image, "/image", "path", false);
    if (m && !r.String(*m, "/image/path", &path)) return false;
  }
  if (const json* source = r.Member(j, "", "source", false)) {
    std::string s;
    if (!r.String(*source, "/source", &s)) return false;
  }
  return true;
}

Result<Figure> FromJson(const json& j, const std::string& name) {
  JsonReader r(name);
  Figure figure;
  if (!r.Object(j, "") || !r.OnlyKnown(j, "", {"keysketch_figure", "joints", "bones", "image", "source"}) ||
      !r.Version(j, "keysketch_figure", 1) || !ReadDrawnJoints(r, j, "", kMaxFigureJoints, &figure.joints_px) ||
      !ReadBones(r, j, &figure) || !CheckImageAndSource(r, j)) {
    return Error{r.error()};
  }
  Status valid = ValidateFigure(figure, name);
  if (!valid) return Error{valid.error()};
  return figure;
}

}  // namespace

Result<Figure> ParseFigure(const std::string& json_text, const std::string& name) {
  Result<json> j = ParseJson(json_text, name);
  if (!j) return Error{j.error()};
  return FromJson(*j, name);
}

Result<Figure> ReadFigure(const std::string& path) {
  Result<json> j = ReadJsonFile(path);
  if (!j) return Error{j.error()};
  return FromJson(*j, path);
}

std::string FigureToJson(const Figure& figure) {
  // One joint and one bone a line: figure files are read and edited by people too.
  std::string text = "{\n \"keysketch_figure\": 1,\n \"joints\": [";
  for (size_t j = 0; j < figure.joints_px.size(); ++j) {
    text += (j ? ",\n  " : "\n  ") + json({figure.joints_px[j].x(), figure.joints_px[j].y()}).dump();
  }
  text += "\n ],\n \"bones\": [";
  for (size_t b = 0; b < figure.bones.size(); ++b) {
    text += (b ? ", " : "") + json({figure.bones[b].first, figure.bones[b].second}).dump();
  }
  return text + "]\n}";
}

}  // namespace keysketch::io
