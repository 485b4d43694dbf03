#include "render/image_io.h"

#include <algorithm>
#include <cctype>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include <jpeglib.h>
#include <png.h>

namespace holistic::render {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

enum class Format { kNone, kPng, kJpeg, kBmp, kNetpbm };

Format sniff(std::FILE* f) {
  unsigned char head[8] = {};
  const size_t n = std::fread(head, 1, sizeof head, f);
  std::rewind(f);
  if (n >= 8 && png_sig_cmp(head, 0, 8) == 0) return Format::kPng;
  if (n >= 3 && head[0] == 0xFF && head[1] == 0xD8 && head[2] == 0xFF) return Format::kJpeg;
  if (n >= 2 && head[0] == 'B' && head[1] == 'M') return Format::kBmp;
  if (n >= 2 && head[0] == 'P' && (head[1] == '5' || head[1] == '6')) return Format::kNetpbm;
  return Format::kNone;
}

// Largest side read from the simple formats' headers: a corrupt header must not ask for
// gigabytes.
constexpr long kMaxSide = 1 << 15;

std::vector<unsigned char> slurp(std::FILE* f) {
  std::vector<unsigned char> bytes;
  unsigned char buf[1 << 16];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) bytes.insert(bytes.end(), buf, buf + n);
  return bytes;
}

unsigned le16(const unsigned char* p) { return p[0] | (p[1] << 8); }
long le32(const unsigned char* p) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                                   (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24));
}

// Uncompressed Windows bitmaps of 8 (palette), 24 or 32 bits, bottom-up or top-down.
bool read_bmp(std::FILE* f, bool header_only, cv::Mat* out, int* width, int* height) {
  const std::vector<unsigned char> b = slurp(f);
  if (b.size() < 54) return false;
  const long offset = le32(&b[10]), info_size = le32(&b[14]), w = le32(&b[18]), h_signed = le32(&b[22]);
  const unsigned bpp = le16(&b[28]);
  const long compression = le32(&b[30]);
  const long h = h_signed < 0 ? -h_signed : h_signed;
  if (info_size < 40 || w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide) return false;
  if (header_only) {
    *width = static_cast<int>(w);
    *height = static_cast<int>(h);
    return true;
  }
  if (!(bpp == 8 || bpp == 24 || bpp == 32) || !(compression == 0 || (compression == 3 && bpp == 32))) return false;
  const size_t stride = ((static_cast<size_t>(w) * bpp + 31) / 32) * 4;
  if (offset < 14 + info_size || static_cast<size_t>(offset) + stride * static_cast<size_t>(h) > b.size()) return false;
  const unsigned char* palette = &b[14 + info_size];
  long colours = le32(&b[46]);
  if (bpp == 8 && colours == 0) colours = 256;
  if (bpp == 8 && (colours > 256 || 14 + info_size + 4 * colours > offset)) return false;
  cv::Mat img(static_cast<int>(h), static_cast<int>(w), CV_8UC3);
  for (long y = 0; y < h; ++y) {
    const unsigned char* row = &b[static_cast<size_t>(offset) + stride * static_cast<size_t>(h_signed < 0 ? y : h - 1 - y)];
    unsigned char* d = img.ptr<unsigned char>(static_cast<int>(y));
    for (long x = 0; x < w; ++x, d += 3) {
      const unsigned char* px = bpp == 8 ? (row[x] < colours ? palette + 4 * row[x] : palette) : row + x * (bpp / 8);
      d[0] = px[0];
      d[1] = px[1];
      d[2] = px[2];
    }
  }
  *out = img;
  return true;
}

// Binary netpbm: P5 (grey) and P6 (RGB), 8-bit samples.
bool read_netpbm(std::FILE* f, bool header_only, cv::Mat* out, int* width, int* height) {
  const std::vector<unsigned char> b = slurp(f);
  size_t at = 2;
  long fields[3] = {};
  for (long& v : fields) {
    for (;;) {
      while (at < b.size() && std::isspace(b[at])) ++at;
      if (at < b.size() && b[at] == '#') {
        while (at < b.size() && b[at] != '\n') ++at;
        continue;
      }
      break;
    }
    if (at >= b.size() || !std::isdigit(b[at])) return false;
    for (; at < b.size() && std::isdigit(b[at]) && v <= kMaxSide * 4; ++at) v = 10 * v + (b[at] - '0');
  }
  const long w = fields[0], h = fields[1], maxval = fields[2];
  if (w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide || maxval <= 0) return false;
  if (header_only) {
    *width = static_cast<int>(w);
    *height = static_cast<int>(h);
    return true;
  }
  if (maxval > 255 || at >= b.size() || !std::isspace(b[at])) return false;
  ++at;
  const bool rgb = b[1] == '6';
  const size_t need = static_cast<size_t>(w) * static_cast<size_t>(h) * (rgb ? 3 : 1);
  if (at + need > b.size()) return false;
  cv::Mat img(static_cast<int>(h), static_cast<int>(w), CV_8UC3);
  const unsigned char* s = &b[at];
  for (long y = 0; y < h; ++y) {
    unsigned char* d = img.ptr<unsigned char>(static_cast<int>(y));
    for (long x = 0; x < w; ++x, d += 3) {
      // Samples below maxval 255 stretched to 0..255, as OpenCV's reader does.
      auto level = [&](unsigned v) {
        return static_cast<unsigned char>(maxval == 255 ? v : std::min<long>(255, (v * 255 + maxval / 2) / maxval));
      };
      if (rgb) {
        d[2] = level(*s++);
        d[1] = level(*s++);
        d[0] = level(*s++);
      } else {
        d[0] = d[1] = d[2] = level(*s++);
      }
    }
  }
  *out = img;
  return true;
}

// libjpeg reports errors by calling error_exit, which must not return: it jumps back.
struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
};
[[noreturn]] void jpeg_fail(j_common_ptr cinfo) {
  std::longjmp(reinterpret_cast<JpegError*>(cinfo->err)->jump, 1);
}
void jpeg_quiet(j_common_ptr, int) {}

// The EXIF orientation (1..8) of an APP1 "Exif" marker's TIFF block; 1 when absent.
int exif_orientation(const unsigned char* data, unsigned len) {
  if (len < 14 || std::memcmp(data, "Exif\0\0", 6) != 0) return 1;
  const unsigned char* t = data + 6;
  const unsigned n = len - 6;
  const bool little = t[0] == 'I' && t[1] == 'I';
  if (!little && !(t[0] == 'M' && t[1] == 'M')) return 1;
  auto u16 = [&](unsigned at) -> unsigned {
    return little ? t[at] | (t[at + 1] << 8) : (t[at] << 8) | t[at + 1];
  };
  auto u32 = [&](unsigned at) -> unsigned {
    return little ? u16(at) | (u16(at + 2) << 16) : (u16(at) << 16) | u16(at + 2);
  };
  const unsigned ifd = u32(4);
  if (ifd + 2 > n) return 1;
  const unsigned entries = u16(ifd);
  for (unsigned k = 0; k < entries; ++k) {
    const unsigned e = ifd + 2 + 12 * k;
    if (e + 12 > n) return 1;
    if (u16(e) == 0x0112) {
      const unsigned v = u16(e + 8);
      return v >= 1 && v <= 8 ? static_cast<int>(v) : 1;
    }
  }
  return 1;
}

// As cv::imread applies EXIF orientations.
void orient(int orientation, cv::Mat* img) {
  switch (orientation) {
    case 2: cv::flip(*img, *img, 1); break;
    case 3: cv::flip(*img, *img, -1); break;
    case 4: cv::flip(*img, *img, 0); break;
    case 5: cv::transpose(*img, *img); break;
    case 6: cv::transpose(*img, *img); cv::flip(*img, *img, 1); break;
    case 7: cv::transpose(*img, *img); cv::flip(*img, *img, -1); break;
    case 8: cv::transpose(*img, *img); cv::flip(*img, *img, 0); break;
    default: break;
  }
}

// Reads the JPEG in `f`; with `header_only` just its stored size.
bool read_jpeg(std::FILE* f, bool header_only, cv::Mat* out, int* width, int* height) {
  jpeg_decompress_struct cinfo;
  JpegError err;
  cinfo.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = jpeg_fail;
  err.mgr.emit_message = jpeg_quiet;
  // Set before the jump target, read after a jump: volatile so the value survives.
  cv::Mat* volatile result = out;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&cinfo);
    if (result) result->release();
    return false;
  }
  jpeg_create_decompress(&cinfo);
  jpeg_stdio_src(&cinfo, f);
  if (!header_only) jpeg_save_markers(&cinfo, JPEG_APP0 + 1, 0xFFFF);
  jpeg_read_header(&cinfo, TRUE);
  if (header_only) {
    *width = static_cast<int>(cinfo.image_width);
    *height = static_cast<int>(cinfo.image_height);
    jpeg_destroy_decompress(&cinfo);
    return true;
  }
  int orientation = 1;
  for (jpeg_saved_marker_ptr m = cinfo.marker_list; m; m = m->next)
    if (m->marker == JPEG_APP0 + 1 && orientation == 1) orientation = exif_orientation(m->data, m->data_length);
  const bool cmyk = cinfo.num_components == 4;
  cinfo.out_color_space = cmyk ? JCS_CMYK : JCS_EXT_BGR;
  jpeg_start_decompress(&cinfo);
  cv::Mat img(static_cast<int>(cinfo.output_height), static_cast<int>(cinfo.output_width),
              cmyk ? CV_8UC4 : CV_8UC3);
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = img.ptr<unsigned char>(static_cast<int>(cinfo.output_scanline));
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  if (cmyk) {
    // Adobe's inverted CMYK, as OpenCV converts it: each of C, M, Y times K over 255.
    cv::Mat bgr(img.rows, img.cols, CV_8UC3);
    for (int y = 0; y < img.rows; ++y) {
      const unsigned char* s = img.ptr<unsigned char>(y);
      unsigned char* d = bgr.ptr<unsigned char>(y);
      for (int x = 0; x < img.cols; ++x, s += 4, d += 3) {
        const int k = s[3];
        d[0] = static_cast<unsigned char>(k * s[2] / 255);
        d[1] = static_cast<unsigned char>(k * s[1] / 255);
        d[2] = static_cast<unsigned char>(k * s[0] / 255);
      }
    }
    img = bgr;
  }
  orient(orientation, &img);
  *out = img;
  return true;
}

bool read_png(std::FILE* f, bool header_only, cv::Mat* out, int* width, int* height) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return false;
  }
  cv::Mat* volatile result = out;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    if (result) result->release();
    return false;
  }
  png_init_io(png, f);
  png_read_info(png, info);
  const int w = static_cast<int>(png_get_image_width(png, info));
  const int h = static_cast<int>(png_get_image_height(png, info));
  if (header_only) {
    *width = w;
    *height = h;
    png_destroy_read_struct(&png, &info, nullptr);
    return true;
  }
  // To 8-bit BGR whatever the file holds.
  png_set_expand(png);  // palette to RGB, grey below 8 bits to 8, tRNS to alpha
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_gray_to_rgb(png);
  png_set_bgr(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_channels(png, info) != 3 || png_get_bit_depth(png, info) != 8) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  cv::Mat img(h, w, CV_8UC3);
  std::vector<png_bytep> rows(static_cast<size_t>(h));
  for (int y = 0; y < h; ++y) rows[static_cast<size_t>(y)] = img.ptr<unsigned char>(y);
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  *out = img;
  return true;
}

void append_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}
void flush_nothing(png_structp) {}

}  // namespace

cv::Mat read_image_bgr(const std::string& path) {
  const File f(std::fopen(path.c_str(), "rb"));
  cv::Mat img;
  if (!f) return img;
  int w = 0, h = 0;
  switch (sniff(f.get())) {
    case Format::kPng: read_png(f.get(), false, &img, &w, &h); break;
    case Format::kJpeg: read_jpeg(f.get(), false, &img, &w, &h); break;
    case Format::kBmp: read_bmp(f.get(), false, &img, &w, &h); break;
    case Format::kNetpbm: read_netpbm(f.get(), false, &img, &w, &h); break;
    case Format::kNone: break;
  }
  return img;
}

bool read_image_dimensions(const std::string& path, int* width, int* height) {
  const File f(std::fopen(path.c_str(), "rb"));
  if (!f) return false;
  switch (sniff(f.get())) {
    case Format::kPng: return read_png(f.get(), true, nullptr, width, height);
    case Format::kJpeg: return read_jpeg(f.get(), true, nullptr, width, height);
    case Format::kBmp: return read_bmp(f.get(), true, nullptr, width, height);
    case Format::kNetpbm: return read_netpbm(f.get(), true, nullptr, width, height);
    case Format::kNone: return false;
  }
  return false;
}

std::string encode_png(const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_8U || !(image.channels() == 1 || image.channels() == 3 || image.channels() == 4))
    throw std::runtime_error("cannot encode a PNG image: expected 8-bit grey, BGR or BGRA");
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("cannot encode a PNG image: out of memory");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("cannot encode a PNG image");
  }
  png_set_write_fn(png, &out, append_bytes, flush_nothing);
  const int type = image.channels() == 1   ? PNG_COLOR_TYPE_GRAY
                   : image.channels() == 3 ? PNG_COLOR_TYPE_RGB
                                           : PNG_COLOR_TYPE_RGBA;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows), 8, type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  if (image.channels() > 1) png_set_bgr(png);
  for (int y = 0; y < image.rows; ++y) png_write_row(png, image.ptr<unsigned char>(y));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace holistic::render
