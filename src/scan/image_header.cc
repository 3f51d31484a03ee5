// Width and height from an image file's header, without decoding: so a page over the pixel limit is refused before
// any decoder allocates for it. OpenCV's own limit (OPENCV_IO_MAX_IMAGE_PIXELS) is read once per process from the
// environment, so it cannot carry a per-call limit.
#include <bitset>
#include <cstdint>
#include <set>
#include <string>

#include "scan_internal.h"

namespace keysketch::scan::internal {
namespace {

struct Bytes {
  std::string_view s;
  bool little = false;
  bool Has(size_t at, size_t n) const { return at <= s.size() && n <= s.size() - at; }
  std::uint64_t U(size_t at, int n) const {  // caller checked Has(at, n)
    std::uint64_t v = 0;
    for (int k = 0; k < n; ++k) {
      const std::uint64_t byte = static_cast<unsigned char>(s[at + k]);
      v |= little ? byte << (8 * k) : byte << (8 * (n - 1 - k));
    }
    return v;
  }
};

bool StartsWith(std::string_view s, const char* magic, size_t n) {
  return s.size() >= n && s.compare(0, n, magic, n) == 0;
}

ImageHeader Png(std::string_view s) {
  ImageHeader h;
  h.format = ImageFormat::kPng;
  const Bytes b{s};
  if (b.Has(12, 12) && s.compare(12, 4, "IHDR") == 0) h.width = b.U(16, 4), h.height = b.U(20, 4);
  return h;
}

// Markers up to the first frame header (SOF0–SOF15 but DHT C4, JPG C8, DAC CC); none before the scan: unknown.
ImageHeader Jpeg(std::string_view s) {
  ImageHeader h;
  h.format = ImageFormat::kJpeg;
  const Bytes b{s};
  size_t i = 2;
  while (b.Has(i, 2)) {
    if (static_cast<unsigned char>(s[i]) != 0xFF) return h;
    const unsigned m = static_cast<unsigned char>(s[i + 1]);
    if (m == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (m == 0x01 || (m >= 0xD0 && m <= 0xD8)) {  // markers without a length
      i += 2;
      continue;
    }
    if (m == 0xD9 || m == 0xDA || !b.Has(i + 2, 2)) return h;
    const size_t length = b.U(i + 2, 2);
    if (length < 2) return h;
    if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
      if (b.Has(i + 5, 4)) h.height = b.U(i + 5, 2), h.width = b.U(i + 7, 2);
      return h;
    }
    i += 2 + length;
  }
  return h;
}

// Every image file directory (page), classic TIFF and BigTIFF: the page with the most pixels gives the size, so a
// small first page cannot hide a huge later one. A directory listing a tag twice is refused: readers disagree on
// which entry counts (libtiff decodes with the first ImageWidth while a check of the last would pass).
constexpr int kMaxTiffPages = 1000;

// Where a directory's parts are: classic TIFF and BigTIFF differ in the sizes of counts, entries and offsets.
struct TiffLayout {
  size_t count_size, entry_size, value_at, next_size;
};

// Page `page`'s ImageWidth and ImageLength (0 when not given) and NewSubfileType (0 when not given) from its
// directory's `entries` entries at `ifd`; why the directory is malformed, or empty.
std::string TiffPageSize(const Bytes& b, const TiffLayout& l, std::uint64_t ifd, std::uint64_t entries, int page,
                         std::uint64_t* width, std::uint64_t* height, std::uint64_t* subfile_type) {
  std::bitset<65536> tags;
  for (std::uint64_t e = 0; e < entries; ++e) {
    const size_t at = ifd + l.count_size + e * l.entry_size;
    const std::uint64_t tag = b.U(at, 2), type = b.U(at + 2, 2);
    if (tags.test(tag)) {
      return "the TIFF directory of page " + std::to_string(page) + " lists tag " + std::to_string(tag) +
             (tag == 256   ? " (ImageWidth)"
              : tag == 257 ? " (ImageLength)"
                           : "") +
             " twice";
    }
    tags.set(tag);
    const int n = type == 3 ? 2 : type == 4 ? 4 : type == 16 ? 8 : 0;  // SHORT, LONG, LONG8
    if (n == 0 || (tag != 256 && tag != 257 && tag != 254)) continue;
    (tag == 256 ? *width : tag == 257 ? *height : *subfile_type) = b.U(at + l.value_at, n);
  }
  return "";
}

ImageHeader Tiff(std::string_view s) {
  ImageHeader h;
  h.format = ImageFormat::kTiff;
  Bytes b{s, s[0] == 'I'};
  if (!b.Has(0, 8)) return h;
  const bool big = b.U(2, 2) == 43;
  if (big && !b.Has(8, 8)) return h;
  std::uint64_t ifd = big ? b.U(8, 8) : b.U(4, 4);
  const TiffLayout layout = big ? TiffLayout{8, 20, 12, 8} : TiffLayout{2, 12, 8, 4};
  const size_t count_size = layout.count_size, entry_size = layout.entry_size, next_size = layout.next_size;
  std::set<std::uint64_t> seen_ifds;
  std::uint64_t entries_read = 0;  // directories that do not overlap hold at most the file's size in entries
  for (int page = 1; ifd != 0; ++page) {
    if (page > kMaxTiffPages) {
      h.malformed = "the TIFF file has more than " + std::to_string(kMaxTiffPages) + " pages";
      return h;
    }
    if (!seen_ifds.insert(ifd).second) {
      h.malformed = "the TIFF file's directories form a loop (page " + std::to_string(page) + ")";
      return h;
    }
    // Writers may put the directory after the pixel data: a file cut short loses it.
    if (!b.Has(ifd, count_size)) return h.truncated = true, h;
    const std::uint64_t entries = b.U(ifd, static_cast<int>(count_size));
    if (entries > s.size() / entry_size || !b.Has(ifd + count_size, entries * entry_size + next_size)) {
      return h.truncated = true, h;
    }
    entries_read += entries;
    if (entries_read > s.size() / entry_size) {
      h.malformed = "the TIFF file's directories overlap (page " + std::to_string(page) + ")";
      return h;
    }
    std::uint64_t width = 0, height = 0, subfile_type = 0;
    h.malformed = TiffPageSize(b, layout, ifd, entries, page, &width, &height, &subfile_type);
    if (!h.malformed.empty()) return h;
    // The largest page, compared without multiplying exactly (BigTIFF sides may overflow a 64-bit product). A
    // first page without a size leaves the file sizeless, which is refused; a later one holds nothing to decode.
    if (page == 1 && (width == 0 || height == 0)) return h;
    if (width > 0 && height > 0 &&
        static_cast<long double>(width) * height > static_cast<long double>(h.width) * h.height) {
      h.width = width, h.height = height;
    }
    ifd = b.U(ifd + count_size + entries * entry_size, static_cast<int>(next_size));
    // A page of its own: sized, and neither a reduced copy of another (a scanner's thumbnail, bit 0) nor a mask
    // (bit 2).
    if (page > 1 && width > 0 && height > 0 && (subfile_type & 5) == 0) ++h.pages;
  }
  return h;
}

// BITMAPCOREHEADER (12 bytes: 16-bit sizes) or the later headers (32-bit, height negative for top-down rows).
ImageHeader Bmp(std::string_view s) {
  ImageHeader h;
  h.format = ImageFormat::kBmp;
  const Bytes b{s, true};
  if (!b.Has(14, 4)) return h;
  const std::uint64_t header_size = b.U(14, 4);
  std::uint64_t bits = 0, compression = 0;
  if (header_size == 12 && b.Has(18, 8)) {
    h.width = b.U(18, 2), h.height = b.U(20, 2), bits = b.U(24, 2);
  } else if (header_size >= 40 && b.Has(18, 16)) {
    const auto width = static_cast<std::int32_t>(b.U(18, 4)), height = static_cast<std::int32_t>(b.U(22, 4));
    h.width = width < 0 ? 0 : static_cast<std::uint64_t>(width);
    h.height = static_cast<std::uint64_t>(height < 0 ? -std::int64_t{height} : std::int64_t{height});
    bits = b.U(28, 2), compression = b.U(30, 4);
  }
  // Uncompressed rows (BI_RGB, BI_BITFIELDS) have a known size: a file shorter than its pixel data is truncated.
  if ((compression == 0 || compression == 3) && bits > 0 && h.width < (1u << 24) && h.height < (1u << 24)) {
    const std::uint64_t row = (h.width * bits + 31) / 32 * 4;
    h.truncated = b.U(10, 4) + row * h.height > s.size();
  }
  return h;
}

}  // namespace

ImageHeader ReadImageHeader(std::string_view bytes) {
  if (StartsWith(bytes, "\x89PNG\r\n\x1A\n", 8)) {
    ImageHeader h = Png(bytes);
    // A PNG ends with its IEND chunk (allowing a little trailing junk).
    h.truncated = bytes.find("IEND", bytes.size() >= 64 ? bytes.size() - 64 : 0) == std::string_view::npos;
    return h;
  }
  if (StartsWith(bytes, "\xFF\xD8\xFF", 3)) {
    ImageHeader h = Jpeg(bytes);
    // A JPEG ends with its end-of-image marker after the last scan.
    const size_t eoi = bytes.rfind("\xFF\xD9"), sos = bytes.rfind("\xFF\xDA");
    h.truncated = eoi == std::string_view::npos || sos == std::string_view::npos || eoi < sos;
    return h;
  }
  if (StartsWith(bytes, "II*\0", 4) || StartsWith(bytes, "MM\0*", 4) || StartsWith(bytes, "II+\0", 4) ||
      StartsWith(bytes, "MM\0+", 4)) {
    return Tiff(bytes);
  }
  if (StartsWith(bytes, "BM", 2)) return Bmp(bytes);
  return {};
}

}  // namespace keysketch::scan::internal
