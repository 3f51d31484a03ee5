// The picture of what was found. Drawn over a reduced, pale grey copy of the page quantised to a few shades, so the
// PNG stays small (a full-size colour page with its paper texture does not compress) while the marks and labels,
// drawn after reducing, stay sharp.
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

constexpr int kMaxSide = 1600;

// OpenCV's Hershey fonts draw ASCII only: the messages' dashes and multiplication signs, spelled out.
std::string Ascii(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (text.compare(i, 3, "\u2013") == 0) {
      out += '-';
      i += 2;
    } else if (text.compare(i, 2, "\u00d7") == 0) {
      out += 'x';
      i += 1;
    } else if (byte < 0x80) {
      out += text[i];
    } else if ((byte & 0xC0) != 0x80) {  // any other character, once
      out += '?';
    }
  }
  return out;
}

// The page's scale in the picture and the sizes of what is drawn on it.
struct Pen {
  double scale = 1;  // picture pixels per page pixel
  double unit = 1;   // grows with the picture, so labels stay legible on big pages
  int thick = 1;
  cv::Point2d At(const cv::Point2d& p) const { return {p.x * scale, p.y * scale}; }
};

// The page in faint grey with the ink over it in pale green.
cv::Mat FaintPage(const cv::Mat& page, const cv::Mat& ink, const cv::Size& size) {
  cv::Mat grey, small_ink;
  cv::cvtColor(page, grey, cv::COLOR_BGR2GRAY);
  cv::resize(grey, grey, size, 0, 0, cv::INTER_AREA);
  cv::resize(ink, small_ink, size, 0, 0, cv::INTER_AREA);
  // Paper and pencil kept faint (175..255), in steps of 16: texture and JPEG noise flatten into few shades.
  grey.forEach<unsigned char>(
      [](unsigned char& g, const int*) { g = static_cast<unsigned char>(175 + (g * 80 / 255) / 16 * 16); });
  cv::Mat picture;
  cv::cvtColor(grey, picture, cv::COLOR_GRAY2BGR);
  picture.setTo(cv::Scalar(190, 225, 190), small_ink > 64);   // faint ink (kFaintInk), paler
  picture.setTo(cv::Scalar(120, 200, 120), small_ink > 192);  // the ink that was read, in pale green
  return picture;
}

// Figure `f` (from 0): its box and number (the warnings', none for edge ink that is no figure), bones, bridged gaps
// and labeled joints.
void DrawFigure(cv::Mat& picture, const Pen& pen, const FoundFigure& fig, size_t f,
                const std::vector<std::vector<std::string>>& labels) {
  const double unit = pen.unit;
  const int thick = pen.thick;
  const cv::Scalar colour = fig.ok ? cv::Scalar(200, 60, 0) : cv::Scalar(0, 0, 230);
  const cv::Rect box(pen.At(fig.box.tl()), pen.At(fig.box.br()));
  cv::rectangle(picture, box, colour, thick);
  if (fig.number >= 0) {
    cv::putText(picture, std::to_string(fig.number + 1), box.tl() + cv::Point(0, -static_cast<int>(4 * unit)),
                cv::FONT_HERSHEY_SIMPLEX, 0.8 * unit, colour, thick, cv::LINE_AA);
  }
  for (const auto& [a, b] : fig.bones)
    cv::line(picture, pen.At(fig.joints[a]), pen.At(fig.joints[b]), colour, thick, cv::LINE_AA);
  for (const Bridge& gap : fig.bridges) {  // gaps closed in the ink, ringed in orange so they are easy to find
    cv::line(picture, pen.At(gap.from), pen.At(gap.to), cv::Scalar(0, 140, 255), 2 * thick, cv::LINE_AA);
    cv::circle(picture, (pen.At(gap.from) + pen.At(gap.to)) * 0.5, static_cast<int>(std::lround(8 * unit)),
               cv::Scalar(0, 140, 255), thick, cv::LINE_AA);
  }
  for (size_t j = 0; j < fig.joints.size(); ++j) {
    const cv::Point2d p = pen.At(fig.joints[j]);
    cv::circle(picture, p, static_cast<int>(std::lround(3 * unit)), cv::Scalar(0, 0, 230), cv::FILLED, cv::LINE_AA);
    const std::string& text = f < labels.size() && j < labels[f].size() ? labels[f][j] : std::to_string(j);
    cv::putText(picture, text, p + cv::Point2d(5 * unit, -3 * unit), cv::FONT_HERSHEY_SIMPLEX, 0.45 * unit,
                cv::Scalar(120, 0, 120), 1, cv::LINE_AA);
  }
}

// The message at the top, wrapped at word breaks to the picture's width.
void WriteMessage(cv::Mat& picture, const Pen& pen, const std::string& message) {
  std::istringstream words(Ascii(message));
  std::string word, line;
  int y = static_cast<int>(25 * pen.unit);
  const auto flush = [&] {
    cv::putText(picture, line, cv::Point(static_cast<int>(10 * pen.unit), y), cv::FONT_HERSHEY_SIMPLEX, 0.6 * pen.unit,
                cv::Scalar(0, 0, 230), pen.thick, cv::LINE_AA);
    y += static_cast<int>(24 * pen.unit);
  };
  while (words >> word) {
    const std::string longer = line.empty() ? word : line + " " + word;
    int baseline = 0;
    if (!line.empty() && cv::getTextSize(longer, cv::FONT_HERSHEY_SIMPLEX, 0.6 * pen.unit, pen.thick, &baseline).width >
                             picture.cols - 20 * pen.unit) {
      flush();
      line = word;
    } else {
      line = longer;
    }
  }
  if (!line.empty()) flush();
}

}  // namespace

Result<std::string> DebugPicturePng(const cv::Mat& page, const cv::Mat& ink, const std::vector<FoundFigure>& found,
                                    const std::vector<std::vector<std::string>>& labels, const std::string& message) {
  Pen pen;
  pen.scale = std::min(1.0, static_cast<double>(kMaxSide) / std::max(page.cols, page.rows));
  const cv::Size size(std::max(1, static_cast<int>(std::lround(page.cols * pen.scale))),
                      std::max(1, static_cast<int>(std::lround(page.rows * pen.scale))));
  pen.unit = std::max(1.0, std::max(size.width, size.height) / 1000.0);
  pen.thick = std::max(1, static_cast<int>(std::lround(pen.unit * 1.5)));
  cv::Mat picture = FaintPage(page, ink, size);
  for (size_t f = 0; f < found.size(); ++f) DrawFigure(picture, pen, found[f], f, labels);
  WriteMessage(picture, pen, message);
  return EncodePng(picture, 6);
}

}  // namespace keysketch::scan::internal
