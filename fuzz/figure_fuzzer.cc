// Figure files (docs/figures.md): a figure that reads writes back to the same figure (FigureToJson's numbers read
// back to the same doubles), else one error line.
#include "fuzz_support.h"
#include "keysketch/io/figure_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keysketch;
  Result<Figure> figure = io::ParseFigure(fuzz::Text(data, size), "fuzz.json");
  if (!figure) {
    KEYSKETCH_FUZZ_CHECK(!figure.error().empty() && figure.error().find('\n') == std::string::npos);
    return 0;
  }
  KEYSKETCH_FUZZ_CHECK(figure->joints_px.size() <= static_cast<size_t>(kMaxFigureJoints));
  Result<Figure> again = io::ParseFigure(io::FigureToJson(*figure), "again.json");
  KEYSKETCH_FUZZ_CHECK(again.ok());
  KEYSKETCH_FUZZ_CHECK(again->joints_px == figure->joints_px && again->bones == figure->bones);
  return 0;
}
