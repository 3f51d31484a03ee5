// PNG pages read and debug pictures written with libpng (scan_internal.h, DecodePng and EncodePng).
//
// libpng reports an error by calling our handler, which keeps the message and jumps back to the setjmp of the
// function that called libpng. Each function that sets that jump calls libpng only, and its locals are trivially
// destructible, so the jump skips no destructor.
#include <png.h>

#include <csetjmp>
#include <cstring>
#include <string>

#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

struct Failure {
  char message[256] = "";
};

[[noreturn]] void KeepError(png_structp png, png_const_charp message) {
  auto* failure = static_cast<Failure*>(png_get_error_ptr(png));
  std::strncpy(failure->message, message ? message : "unknown error", sizeof failure->message - 1);
  png_longjmp(png, 1);  // returning, libpng would print the message to stderr before jumping
}

void IgnoreWarning(png_structp, png_const_charp) {}  // a warning is not the artist's business: the page reads

struct Source {
  const unsigned char* data;
  size_t size;
  size_t at = 0;
};

void ReadFromMemory(png_structp png, png_bytep out, size_t n) {
  auto* source = static_cast<Source*>(png_get_io_ptr(png));
  if (n > source->size - source->at) png_error(png, "the file ends inside the image data");
  std::memcpy(out, source->data + source->at, n);
  source->at += n;
}

// Reads the header and sets the transforms: 8-bit BGR rows, BGRA when the image has transparency. The same
// transforms OpenCV's IMREAD_COLOR makes (16 bits cut to their high 8, grey and palettes expanded), but alpha is
// kept for compositing rather than dropped: a drawing app's transparent page has black paper under its alpha.
bool ReadHeader(png_structp png, png_infop info, png_uint_32* width, png_uint_32* height, int* channels) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  const int type = png_get_color_type(png, info);
  if (png_get_bit_depth(png, info) == 16) png_set_strip_16(png);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (type == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if ((type & PNG_COLOR_MASK_COLOR) == 0) png_set_gray_to_rgb(png);
  png_set_bgr(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  *width = png_get_image_width(png, info);
  *height = png_get_image_height(png, info);
  *channels = png_get_channels(png, info);
  return true;
}

bool ReadRows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

// Transparent pixels over white paper: what the artist saw in the app they drew in.
cv::Mat OverWhite(const cv::Mat& bgra) {
  cv::Mat bgr(bgra.size(), CV_8UC3);
  for (int y = 0; y < bgra.rows; ++y) {
    const unsigned char* in = bgra.ptr<unsigned char>(y);
    unsigned char* out = bgr.ptr<unsigned char>(y);
    for (int x = 0; x < bgra.cols; ++x, in += 4, out += 3) {
      const int alpha = in[3];
      for (int c = 0; c < 3; ++c)
        out[c] = static_cast<unsigned char>((in[c] * alpha + 255 * (255 - alpha) + 127) / 255);
    }
  }
  return bgr;
}

struct Sink {
  std::string* bytes;
};

void WriteToMemory(png_structp png, png_bytep data, size_t n) {
  auto* sink = static_cast<Sink*>(png_get_io_ptr(png));
  try {
    sink->bytes->append(reinterpret_cast<const char*>(data), n);
  } catch (const std::bad_alloc&) {
    png_error(png, "out of memory");  // no C++ exception may cross libpng's C frames
  }
}

void FlushNothing(png_structp) {}

bool WriteImage(png_structp png, png_infop info, const cv::Mat& image, int compression, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  const bool colour = image.channels() == 3;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows), 8,
               colour ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, compression);
  png_write_info(png, info);
  if (colour) png_set_bgr(png);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

// libpng's structures, destroyed however the function that made them returns (an allocation may throw): the
// jumps stay inside the functions above, so this frame is always unwound as C++ unwinds it.
struct Reader {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~Reader() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

struct Writer {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~Writer() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

}  // namespace

Result<cv::Mat> DecodePng(std::string_view bytes) {
  Failure failure;
  Reader reader;
  png_structp png = reader.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &failure, KeepError, IgnoreWarning);
  png_infop info = reader.info = png ? png_create_info_struct(png) : nullptr;
  if (!info) return Error{"out of memory reading the PNG image"};
  Source source{reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()};
  png_set_read_fn(png, &source, ReadFromMemory);
  png_uint_32 width = 0, height = 0;
  int channels = 0;
  cv::Mat page;
  std::vector<png_bytep> rows;
  bool read = ReadHeader(png, info, &width, &height, &channels);
  // The caller checked the size against the pixel limit, from the same header.
  if (read && (channels == 3 || channels == 4)) {
    page.create(static_cast<int>(height), static_cast<int>(width), channels == 4 ? CV_8UC4 : CV_8UC3);
    for (int y = 0; y < page.rows; ++y) rows.push_back(page.ptr<unsigned char>(y));
    read = ReadRows(png, info, rows.data());
  } else if (read) {
    std::snprintf(failure.message, sizeof failure.message, "%d channels after expansion, not 3 or 4", channels);
    read = false;
  }
  if (!read) return Error{std::string("the PNG image is damaged (") + failure.message + ")"};
  return channels == 4 ? OverWhite(page) : page;
}

Result<std::string> EncodePng(const cv::Mat& image, int compression) {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3) || image.empty()) {
    return Error{"a PNG is written from 8-bit grey or BGR pixels only"};
  }
  Failure failure;
  Writer writer;
  png_structp png = writer.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &failure, KeepError, IgnoreWarning);
  png_infop info = writer.info = png ? png_create_info_struct(png) : nullptr;
  if (!info) return Error{"out of memory writing a PNG image"};
  std::string bytes;
  Sink sink{&bytes};
  png_set_write_fn(png, &sink, WriteToMemory, FlushNothing);
  std::vector<png_bytep> rows;
  for (int y = 0; y < image.rows; ++y) rows.push_back(const_cast<png_bytep>(image.ptr<unsigned char>(y)));
  const bool written = WriteImage(png, info, image, compression, rows.data());
  if (!written) return Error{std::string("could not write the PNG image (") + failure.message + ")"};
  return bytes;
}

}  // namespace keysketch::scan::internal
