// Reading photos and writing pictures with libpng and libjpeg(-turbo) directly: OpenCV's
// image codecs pulled 120 shared libraries (GDAL, ICU, ...) into every process that
// reads a photo, about 95 ms of loading here before the first pixel.
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace holistic::render {

// The image at `path` as 8-bit BGR (CV_8UC3), what cv::imread(path, cv::IMREAD_COLOR)
// returns for PNG and JPEG files: grey and palette images expanded, alpha dropped,
// 16-bit samples cut to their high byte, a JPEG's EXIF orientation applied. Also read:
// uncompressed BMP (8-bit palette, 24 and 32 bits) and binary PGM and PPM (P5, P6; 8-bit
// samples). An empty Mat when the file cannot be read or is of another format (TIFF,
// WebP: convert those to PNG or JPEG).
cv::Mat read_image_bgr(const std::string& path);

// Width and height in pixels as the file stores them (no EXIF orientation), read from
// the header; false when the file is not a readable image of the formats above.
bool read_image_dimensions(const std::string& path, int* width, int* height);

// A PNG of an 8-bit grey, BGR or BGRA image (zlib level 3: a quarter of the default's
// time for files a few percent larger). Throws std::runtime_error on any other type.
std::string encode_png(const cv::Mat& image);

}  // namespace holistic::render
