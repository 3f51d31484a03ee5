// OpenCV's image codecs, loaded when first needed (scan_internal.h, DecodeImage and EncodePng).
//
// Debian's libopencv_imgcodecs brings GDAL, GDCM and some 150 other libraries with it. Linked, they were loaded
// and relocated at every start of every program with the scan reader in it, scanning or not: `keysketch --version`
// took 119 ms of CPU with them against 16 ms without (perf stat -r 10). Opened on the first page read, only a scan
// pays for them. The functions are looked up by their C++ names; the static_asserts below keep the types
// those names stand for the same as the header's.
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
using Imencode = bool (*)(const cv::String&, cv::InputArray, std::vector<uchar>&, const std::vector<int>&);
// Unevaluated, so nothing is linked: the cast compiles only while one overload has exactly that type.
static_assert(std::is_same_v<decltype(static_cast<Imdecode>(&cv::imdecode)), Imdecode>);
static_assert(std::is_same_v<decltype(&cv::imencode), Imencode>);
// The Itanium C++ ABI's names of those two (nm -D libopencv_imgcodecs.so).
constexpr const char* kImdecodeName = "_ZN2cv8imdecodeERKNS_11_InputArrayEi";
constexpr const char* kImencodeName =
    "_ZN2cv8imencodeERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEERKNS_11_InputArrayERSt6vectorIhSaIhEERK"
    "SB_IiSaIiEE";

struct Codecs {
  Imdecode imdecode = nullptr;
  Imencode imencode = nullptr;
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
    c.imencode = reinterpret_cast<Imencode>(dlsym(library, kImencodeName));
    if (!c.imdecode || !c.imencode) {
      c.error = std::string("OpenCV's image codecs (") + KEYSKETCH_IMGCODECS_SONAME +
                ") lack cv::imdecode or cv::imencode: not the OpenCV this program was built with";
    }
    return c;
  }();
  return codecs;
}

}  // namespace

Result<cv::Mat> DecodeImage(const cv::Mat& bytes) {
  const Codecs& codecs = LoadedCodecs();
  if (!codecs.error.empty()) return Error{codecs.error};
  return codecs.imdecode(bytes, cv::IMREAD_COLOR);  // applies the EXIF orientation
}

Result<std::string> EncodePng(const cv::Mat& image, int compression) {
  const Codecs& codecs = LoadedCodecs();
  if (!codecs.error.empty()) return Error{codecs.error};
  std::vector<uchar> png;
  if (!codecs.imencode(".png", image, png, {cv::IMWRITE_PNG_COMPRESSION, compression})) {
    return Error{"OpenCV could not encode a PNG image"};
  }
  return std::string(png.begin(), png.end());
}

}  // namespace keysketch::scan::internal
