// JPEG pages read with libjpeg-turbo, turned upright by their EXIF orientation (scan_internal.h, DecodeJpeg).
//
// libjpeg reports an error by calling error_exit, which must not return: ours keeps the message and jumps back to
// the setjmp in ReadJpeg. ReadJpeg calls libjpeg only, and its locals are trivially destructible, so the jump skips
// no destructor.
#include <cstdio>  // jpeglib.h uses FILE without including it

#include <jpeglib.h>
// jerror.h after jpeglib.h, which it needs
#include <jerror.h>

#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <string>

#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

struct Failure {
  jpeg_error_mgr manager;  // first: libjpeg's pointer to it is a pointer to the whole
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = "";
  char damage[JMSG_LENGTH_MAX] = "";  // the first warning that the data is damaged, or empty
};

[[noreturn]] void JumpBack(j_common_ptr jpeg) {
  auto* failure = reinterpret_cast<Failure*>(jpeg->err);
  (*jpeg->err->format_message)(jpeg, failure->message);
  std::longjmp(failure->jump, 1);
}

// Warnings are not printed; the first that says the data is damaged (a segment libjpeg read round, leaving grey) is
// kept. Bytes between segments (JWRN_EXTRANEOUS_DATA, which some cameras write) damage nothing.
void Quiet(j_common_ptr jpeg, int level) {
  auto* failure = reinterpret_cast<Failure*>(jpeg->err);
  if (level >= 0 || failure->damage[0] != '\0' || jpeg->err->msg_code == JWRN_EXTRANEOUS_DATA) return;
  (*jpeg->err->format_message)(jpeg, failure->damage);
}

enum class Outcome { kRead, kFailed, kNotBgr };

// The EXIF orientation tag (0x0112) of an APP1 "Exif" marker: 1 (upright) when there is none or it is malformed.
int ExifOrientation(const unsigned char* data, size_t size) {
  if (size < 14 || std::memcmp(data, "Exif\0\0", 6) != 0) return 1;
  const unsigned char* tiff = data + 6;
  const size_t n = size - 6;
  const bool little = tiff[0] == 'I' && tiff[1] == 'I';
  if (!little && !(tiff[0] == 'M' && tiff[1] == 'M')) return 1;
  const auto u = [&](size_t at, int bytes) -> std::uint32_t {
    std::uint32_t v = 0;
    for (int k = 0; k < bytes; ++k) v |= std::uint32_t{tiff[at + k]} << (8 * (little ? k : bytes - 1 - k));
    return v;
  };
  const size_t ifd = u(4, 4);
  if (ifd > n || n - ifd < 2) return 1;
  const size_t entries = u(ifd, 2);
  for (size_t e = 0; e < entries; ++e) {
    const size_t at = ifd + 2 + 12 * e;
    if (at > n || n - at < 12) return 1;
    if (u(at, 2) == 0x0112 && u(at + 2, 2) == 3 && u(at + 4, 4) == 1) {
      const std::uint32_t value = u(at + 8, 2);
      return value >= 1 && value <= 8 ? static_cast<int>(value) : 1;
    }
  }
  return 1;
}

Outcome ReadJpeg(jpeg_decompress_struct* jpeg, Failure* failure, std::string_view bytes, cv::Mat* page,
                 int* orientation) {
  if (setjmp(failure->jump)) return Outcome::kFailed;
  jpeg_create_decompress(jpeg);
  jpeg_mem_src(jpeg, reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<unsigned long>(bytes.size()));
  jpeg_save_markers(jpeg, JPEG_APP0 + 1, 0xFFFF);
  jpeg_read_header(jpeg, TRUE);
  // CMYK and YCCK (print files) are left to OpenCV, which inverts Adobe's CMYK as it should.
  if (jpeg->num_components == 4) return Outcome::kNotBgr;
  jpeg->out_color_space = JCS_EXT_BGR;  // grey and YCbCr alike, as OpenCV's IMREAD_COLOR asks
  jpeg_start_decompress(jpeg);
  // The caller checked the size against the pixel limit, from the same header.
  page->create(static_cast<int>(jpeg->output_height), static_cast<int>(jpeg->output_width), CV_8UC3);
  while (jpeg->output_scanline < jpeg->output_height) {
    JSAMPROW row = page->ptr<unsigned char>(static_cast<int>(jpeg->output_scanline));
    jpeg_read_scanlines(jpeg, &row, 1);
  }
  for (jpeg_saved_marker_ptr m = jpeg->marker_list; m; m = m->next) {
    if (m->marker == JPEG_APP0 + 1 && m->data_length >= 6 && std::memcmp(m->data, "Exif\0\0", 6) == 0) {
      *orientation = ExifOrientation(m->data, m->data_length);
      break;
    }
  }
  jpeg_finish_decompress(jpeg);
  return Outcome::kRead;
}

// The picture as it is meant to be seen, by EXIF's orientation (the turns OpenCV's imdecode makes).
cv::Mat Upright(cv::Mat page, int orientation) {
  if (orientation >= 5) cv::transpose(page, page);
  switch (orientation) {
    case 2: cv::flip(page, page, 1); break;
    case 3: cv::flip(page, page, -1); break;
    case 4: cv::flip(page, page, 0); break;
    case 6: cv::flip(page, page, 1); break;
    case 7: cv::flip(page, page, -1); break;
    case 8: cv::flip(page, page, 0); break;
    default: break;
  }
  return page;
}

// The decompressor, destroyed however DecodeJpeg returns (allocating the page may throw): the jump stays inside
// ReadJpeg, so DecodeJpeg's frame is always unwound as C++ unwinds it. Zeroed first, it is safe to destroy
// whether or not jpeg_create_decompress ran.
struct Decompressor {
  jpeg_decompress_struct jpeg;
  Decompressor() { std::memset(&jpeg, 0, sizeof jpeg); }
  ~Decompressor() { jpeg_destroy_decompress(&jpeg); }
  Decompressor(const Decompressor&) = delete;
  Decompressor& operator=(const Decompressor&) = delete;
};

}  // namespace

Result<cv::Mat> DecodeJpeg(std::string_view bytes, std::string* damage) {
  Failure failure;  // before the decompressor, which points to it until it is destroyed
  Decompressor decompressor;
  jpeg_decompress_struct& jpeg = decompressor.jpeg;
  jpeg.err = jpeg_std_error(&failure.manager);
  failure.manager.error_exit = JumpBack;
  failure.manager.emit_message = Quiet;
  cv::Mat page;
  int orientation = 1;
  const Outcome outcome = ReadJpeg(&jpeg, &failure, bytes, &page, &orientation);
  if (outcome == Outcome::kFailed) return Error{std::string("the JPEG image is damaged (") + failure.message + ")"};
  if (outcome == Outcome::kNotBgr) return cv::Mat();
  if (damage) *damage = failure.damage;
  return Upright(std::move(page), orientation);
}

}  // namespace keysketch::scan::internal
