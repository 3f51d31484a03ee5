#include "keysketch/io/prior_file.h"

#include <cmath>

#include "json_file.h"

namespace keysketch::io {
namespace {

using nlohmann::json;

Result<DirectionPrior> FromJson(const json& j, const std::string& name, const Skeleton& skeleton) {
  JsonReader r(name);
  auto fail = [&]() { return Error{r.error()}; };
  if (!r.Object(j, "") || !r.OnlyKnown(j, "", {"keysketch_prior", "template", "grid", "fitted_on", "densities"})) {
    return fail();
  }
  if (!r.Version(j, "keysketch_prior", 1)) return fail();
  const json* t = r.Member(j, "", "template", true);
  std::string template_name;
  if (!t || !r.String(*t, "/template", &template_name)) return fail();
  if (template_name != skeleton.name) {
    r.Fail("/template", "a prior for template `" + template_name + "`, not `" + skeleton.name + "`");
    return fail();
  }
  DirectionPrior prior = PriorLayout(skeleton);
  const SphericalDensity grid;
  const json* g = r.Member(j, "", "grid", true);
  if (!g || !r.Array(*g, "/grid")) return fail();
  if (*g != json::array({grid.polar_bins, grid.azimuth_bins})) {
    r.Fail("/grid", "expected [" + std::to_string(grid.polar_bins) + ", " + std::to_string(grid.azimuth_bins) + "]");
    return fail();
  }
  const json* densities = r.Member(j, "", "densities", true);
  if (!densities || !r.Object(*densities, "/densities")) return fail();
  const size_t cells = static_cast<size_t>(grid.polar_bins) * grid.azimuth_bins;
  for (size_t d = 0; d < prior.densities.size(); ++d) {
    const std::string place = "/densities/" + prior.density_names[d];
    const json* values = r.Member(*densities, "/densities", prior.density_names[d], true);
    if (!values || !r.Array(*values, place)) return fail();
    if (values->size() != cells) {
      r.Fail(place, std::to_string(values->size()) + " values; the grid has " + std::to_string(cells));
      return fail();
    }
    prior.densities[d].log_density.resize(cells);
    for (size_t c = 0; c < cells; ++c) {
      double x;
      if (!r.Number((*values)[c], place + "/" + std::to_string(c), &x)) return fail();
      prior.densities[d].log_density[c] = static_cast<float>(x);
    }
  }
  if (densities->size() != prior.densities.size()) {
    r.Fail("/densities", "expected exactly the densities of template `" + skeleton.name + "`");
    return fail();
  }
  return prior;
}

}  // namespace

Result<DirectionPrior> ParsePrior(const std::string& json_text, const std::string& name, const Skeleton& skeleton) {
  Result<json> j = ParseJson(json_text, name);
  if (!j) return Error{j.error()};
  return FromJson(*j, name, skeleton);
}

Result<DirectionPrior> ReadPrior(const std::string& path, const Skeleton& skeleton) {
  Result<json> j = ReadJsonFile(path);
  if (!j) return Error{j.error()};
  return FromJson(*j, path, skeleton);
}

std::string PriorToJson(const DirectionPrior& prior, const Skeleton& skeleton,
                        const std::vector<std::string>& fitted_on) {
  const SphericalDensity grid;
  std::string text = "{\n \"keysketch_prior\": 1,\n \"template\": " + json(skeleton.name).dump() + ",\n \"grid\": [" +
                     std::to_string(grid.polar_bins) + ", " + std::to_string(grid.azimuth_bins) +
                     "],\n \"fitted_on\": " + json(fitted_on).dump() + ",\n \"densities\": {";
  for (size_t d = 0; d < prior.densities.size(); ++d) {
    text += (d ? ",\n  " : "\n  ") + json(prior.density_names[d]).dump() + ": [";
    const auto& values = prior.densities[d].log_density;
    for (size_t c = 0; c < values.size(); ++c) {
      char number[32];
      std::snprintf(number, sizeof number, "%s%.2f", c ? (c % grid.azimuth_bins ? "," : ",\n   ") : "", values[c]);
      text += number;
    }
    text += "]";
  }
  return text + "\n }\n}\n";
}

}  // namespace keysketch::io
