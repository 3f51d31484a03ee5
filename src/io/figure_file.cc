#include "keysketch/io/figure_file.h"

#include "keysketch/io/json_file.h"
#include "keysketch/io/limits.h"

namespace keysketch::io {
namespace {

using nlohmann::json;

Result<Figure> FromJson(const json& j, const std::string& name) {
  JsonReader r(name);
  Figure figure;
  auto fail = [&]() { return Error{r.error()}; };
  if (!r.Object(j, "") || !r.OnlyKnown(j, "", {"keysketch_figure", "joints", "bones", "image", "source"}))
    return fail();
  if (!r.Version(j, "keysketch_figure", 1)) return fail();
  const json* joints = r.Member(j, "", "joints", true);
  if (!joints || !r.Array(*joints, "/joints")) return fail();
  if (joints->size() > static_cast<size_t>(kMaxFigureJoints)) {
    r.Fail("/joints", std::to_string(joints->size()) + " joints; at most " + std::to_string(kMaxFigureJoints));
    return fail();
  }
  for (size_t i = 0; i < joints->size(); ++i) {
    const std::string place = "/joints/" + std::to_string(i);
    const json& p = (*joints)[i];
    if (!r.Array(p, place)) return fail();
    if (p.size() != 2) {
      r.Fail(place, "expected [x, y]");
      return fail();
    }
    double x, y;
    if (!r.NumberWithin(p[0], place + "/0", kMaxDrawnCoordinate, "a drawn coordinate (pixels)", &x) ||
        !r.NumberWithin(p[1], place + "/1", kMaxDrawnCoordinate, "a drawn coordinate (pixels)", &y)) {
      return fail();
    }
    figure.joints_px.emplace_back(x, y);
  }
  const json* bones = r.Member(j, "", "bones", true);
  if (!bones || !r.Array(*bones, "/bones")) return fail();
  for (size_t b = 0; b < bones->size(); ++b) {
    const std::string place = "/bones/" + std::to_string(b);
    const json& e = (*bones)[b];
    if (!r.Array(e, place)) return fail();
    if (e.size() != 2) {
      r.Fail(place, "expected [joint, joint]");
      return fail();
    }
    long long a, c;
    if (!r.Integer(e[0], place + "/0", &a) || !r.Integer(e[1], place + "/1", &c)) return fail();
    const long long n = static_cast<long long>(figure.joints_px.size());
    if (a < 0 || a >= n || c < 0 || c >= n) {
      r.Fail(place, "joint index out of range (the figure has " + std::to_string(n) + " joints)");
      return fail();
    }
    figure.bones.emplace_back(static_cast<int>(a), static_cast<int>(c));
  }
  if (const json* image = r.Member(j, "", "image", false)) {
    if (!r.Object(*image, "/image") || !r.OnlyKnown(*image, "/image", {"width", "height", "path"})) return fail();
    for (const char* key : {"width", "height"}) {
      double size = 0;
      const json* m = r.Member(*image, "/image", key, false);
      if (m && !r.Number(*m, std::string("/image/") + key, &size)) return fail();
      if (m && !(size > 0)) {
        r.Fail(std::string("/image/") + key, "must be a positive number of pixels");
        return fail();
      }
    }
    std::string path;
    const json* m = r.Member(*image, "/image", "path", false);
    if (m && !r.String(*m, "/image/path", &path)) return fail();
  }
  if (const json* source = r.Member(j, "", "source", false)) {
    std::string s;
    if (!r.String(*source, "/source", &s)) return fail();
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
