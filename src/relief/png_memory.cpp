#include "png_memory.hpp"

#include <csetjmp>
#include <string>

#include <png.h>

#include "videt/error.hpp"

namespace videt::relief {
namespace {

struct PngSink {
    std::vector<std::uint8_t>* bytes;
    std::string message;
};

[[noreturn]] void on_error(png_structp png, png_const_charp msg) {
    static_cast<PngSink*>(png_get_error_ptr(png))->message = msg ? msg : "unknown error";
    png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}
void on_write(png_structp png, png_bytep data, png_size_t length) {
    auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
    sink->bytes->insert(sink->bytes->end(), data, data + length);
}
void on_flush(png_structp) {}

bool encode(png_structp png, png_infop info, PngSink& sink, const ImageU8& image, png_bytepp rows) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_set_write_fn(png, &sink, on_write, on_flush);
    png_set_IHDR(png, info, image.width(), image.height(), 8,
                 image.channels() == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 6);
    png_write_info(png, info);
    png_write_image(png, rows);
    png_write_end(png, nullptr);
    return true;
}

}  // namespace

std::vector<std::uint8_t> encode_png(const ImageU8& image) {
    if (image.empty() || (image.channels() != 1 && image.channels() != 3))
        throw Error("texture: PNG encoding needs a non-empty 1- or 3-channel image");
    std::vector<std::uint8_t> bytes;
    PngSink sink{&bytes, {}};
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    struct Guard {
        png_structp* png;
        png_infop* info;
        ~Guard() { png_destroy_write_struct(png, info); }
    } guard{&png, &info};
    std::vector<png_bytep> rows(image.height());
    for (int y = 0; y < image.height(); ++y) rows[y] = const_cast<png_bytep>(image.row(y));
    if (!info || !encode(png, info, sink, image, rows.data()))
        throw Error("texture: PNG encoding failed: " + sink.message);
    return bytes;
}

}  // namespace videt::relief
