// Direct PNG decoding with libpng for the plain layouts (see png_read.hpp).

#include "png_read.hpp"

#include <png.h>

#include <csetjmp>
#include <cstring>
#include <vector>

namespace riemesh::imaging::detail {

namespace {

/// The bytes being decoded, read by libpng through readBytes.
struct Source {
    const unsigned char* data;
    std::size_t size, at;
};

void readBytes(png_structp png, png_bytep out, png_size_t n) {
    Source* s = static_cast<Source*>(png_get_io_ptr(png));
    if (n > s->size - s->at) png_error(png, "truncated");
    std::memcpy(out, s->data + s->at, n);
    s->at += n;
}

void onError(png_structp png, png_const_charp) { png_longjmp(png, 1); }
void onWarning(png_structp, png_const_charp) {}

/// The decoding proper. Every object with a destructor is the caller's (image, rows): libpng
/// reports errors by longjmp back to the setjmp below, which must not skip a destructor.
bool decode(png_structp png, png_infop info, Source* src, cv::Mat* image, std::vector<png_bytep>* rows) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_set_read_fn(png, src, readBytes);
    png_read_info(png, info);
    png_uint_32 width = 0, height = 0;
    int depth = 0, colour = 0, interlace = 0;
    png_get_IHDR(png, info, &width, &height, &depth, &colour, &interlace, nullptr, nullptr);
    const int channels = colour == PNG_COLOR_TYPE_GRAY        ? 1
                         : colour == PNG_COLOR_TYPE_RGB       ? 3
                         : colour == PNG_COLOR_TYPE_RGB_ALPHA ? 4
                                                              : 0;
    // Palettes, grey with alpha, transparency chunks and depths below 8 are left to OpenCV.
    if (channels == 0 || (depth != 8 && depth != 16) || png_get_valid(png, info, PNG_INFO_tRNS) ||
        width > 0x7fffffffU / 4 || height > 0x7fffffffU)
        return false;
    if (depth == 16) png_set_swap(png);  // host (little-endian) order
    if (channels >= 3) png_set_bgr(png);
    if (interlace != PNG_INTERLACE_NONE) png_set_interlace_handling(png);
    png_read_update_info(png, info);
    image->create(int(height), int(width), CV_MAKETYPE(depth == 16 ? CV_16U : CV_8U, channels));
    if (png_get_rowbytes(png, info) != image->step[0]) return false;
    rows->resize(height);
    for (png_uint_32 r = 0; r < height; ++r) (*rows)[r] = image->ptr<png_byte>(int(r));
    png_read_image(png, rows->data());
    png_read_end(png, nullptr);
    return true;
}

}  // namespace

bool readPlainPng(const unsigned char* data, std::size_t size, cv::Mat& image) {
    if (size < 8 || png_sig_cmp(data, 0, 8) != 0) return false;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, onError, onWarning);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    Source src{data, size, 0};
    std::vector<png_bytep> rows;
    const bool ok = info && decode(png, info, &src, &image, &rows);
    png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    if (!ok) image.release();
    return ok;
}

}  // namespace riemesh::imaging::detail
