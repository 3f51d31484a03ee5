// A page's pixels from its file's bytes (scan_internal.h, DecodeImage): PNG and JPEG, the pages people bring, by
// libpng and libjpeg-turbo; TIFF, BMP and CMYK JPEG by OpenCV's image codecs, loaded when first needed.
//
// Debian's libopencv_imgcodecs brings GDAL, GDCM and some 150 other libraries with it. Linked, they were loaded
// and relocated at every start of every program with the scan reader in it, scanning or not: `keysketch --version`
// took 119 ms of CPU with them against 16 ms without (perf stat -r 10). Opened, they cost 78 ms of CPU
// (dlopen alone, perf stat -r 10): a PNG or JPEG page does not pay for them. cv::imdecode is looked up by its C++
// name; the static_assert below keeps the type that name stands for the same as the header's.
#include <dlfcn.h>

#include <opencv2/imgcodecs.hpp>
#include <type_traits>

#include "scan_internal.h"

#ifndef KEYSKETCH_IMGCODECS_SONAME
#error "the build gives KEYSKETCH_IMGCODECS_SONAME, the file name of OpenCV's imgcodecs library to open"
#endif

namespace keysketch::scan::internal {
namespace {

using Imdecode = cv::Mat (*)(cv::InputArray, int);
// Unevaluated, so nothing is linked: the cast compiles only while one overload has exactly that type.
static_assert(std::is_same_v<decltype(static_cast<Imdecode>(&cv::imdecode)), Imdecode>);
// The Itanium C++ ABI's name of it (nm -D libopencv_imgcodecs.so).
constexpr const char* kImdecodeName = "_ZN2cv8imdecodeERKNS_11_InputArrayEi";

struct Codecs {
  Imdecode imdecode = nullptr;
  std::string error;  // why they could not be loaded, or empty
};

const Codecs& LoadedCodecs() {
  static const Codecs codecs = [] {
    Codecs c;
    void* library = dlopen(KEYSKETCH_IMGCODECS_SONAME, RTLD_NOW | RTLD_LOCAL);  // kept open for the process
    if (!library) {
      const char* why = dlerror();
      c.error = std::string("cannot load OpenCV's image codecs (") + (why ? why : KEYSKETCH_IMGCODECS_SONAME) +
                "); is the package libopencv-imgcodecs installed?";
      return c;
    }
    c.imdecode = reinterpret_cast<Imdecode>(dlsym(library, kImdecodeName));
    if (!c.imdecode) {
      c.error = std::string("OpenCV's image codecs (") + KEYSKETCH_IMGCODECS_SONAME +
                ") lack cv::imdecode: not the OpenCV this program was built with";
    }
    return c;
  }();
  return codecs;
}

}  // namespace

Result<cv::Mat> DecodeImage(std::string_view bytes, ImageFormat format, std::string* damage) {
  if (format == ImageFormat::kPng) return DecodePng(bytes);
  if (format == ImageFormat::kJpeg) {
    Result<cv::Mat> page = DecodeJpeg(bytes, damage);
    if (!page || !page->empty()) return page;
  }
  const Codecs& codecs = LoadedCodecs();
  if (!codecs.error.empty()) return Error{codecs.error};
  const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
  return codecs.imdecode(raw, cv::IMREAD_COLOR);  // applies the EXIF orientation
}

}  // namespace keysketch::scan::internal
