#include "videt/image_io.hpp"

#include <png.h>
#include <sys/stat.h>
#include <turbojpeg.h>

#include <nlohmann/json.hpp>

#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "atomic_file.hpp"
#include "core/input_file.hpp"
#include "videt/error.hpp"

namespace videt {
namespace {

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// Opens a regular file (a pipe or a device has no size to check the header against).
FilePtr open_for_reading(const std::string& path) {
    detail::regular_file_size(path);
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error(path + ": cannot open: " + std::strerror(errno));
    return FilePtr(f);
}

std::string size_text(long long width, long long height) { return std::to_string(width) + "x" + std::to_string(height); }

void check_size(const std::string& path, long long width, long long height) {
    if (width <= 0 || height <= 0) throw Error(path + ": invalid image size " + size_text(width, height));
    // Each side is checked before the product, so that the product cannot overflow.
    if (width > kMaxImageSide || height > kMaxImageSide || width * height > kMaxImagePixels)
        throw Error(path + ": image size " + size_text(width, height) + " exceeds the limit (" +
                    std::to_string(kMaxImageSide) + " px a side, " + std::to_string(kMaxImagePixels) + " pixels)");
}

// Bytes left in the file from the current position (the file is left where it was).
long long remaining_bytes(std::FILE* f) {
    const long here = std::ftell(f);
    if (here < 0 || std::fseek(f, 0, SEEK_END) != 0) return -1;
    const long end = std::ftell(f);
    std::fseek(f, here, SEEK_SET);
    return end < 0 ? -1 : end - here;
}

// Data shorter than the header declares is refused before the image is allocated.
void check_data_length(const std::string& path, std::FILE* f, long long needed_bytes, const char* format) {
    const long long left = remaining_bytes(f);
    if (left < 0 || left < needed_bytes)
        throw Error(path + ": truncated " + format + " data (" + std::to_string(std::max(left, 0LL)) +
                    " bytes, the header declares " + std::to_string(needed_bytes) + ")");
}

// Samples of type T (8 or 16 bit) decoded from a file, with the file's own depth.
template <typename T>
struct Decoded {
    Image<T> samples;
    int bit_depth = 8;
};

// ---------------------------------------------------------------- PNG
// libpng reports errors by longjmp. Only trivially destructible locals live in the functions
// that call setjmp, so the jump never skips a C++ destructor.
struct PngContext {
    char message[256] = "corrupt PNG data";
};

[[noreturn]] void png_error_handler(png_structp png, png_const_charp msg) {
    auto* ctx = static_cast<PngContext*>(png_get_error_ptr(png));
    std::snprintf(ctx->message, sizeof ctx->message, "%s", msg);
    png_longjmp(png, 1);
}
void png_warning_handler(png_structp, png_const_charp) {}

// Reads the header and sets up the transformations to 8/16-bit gray or RGB, alpha dropped;
// `to_8_bit` keeps the high byte of 16-bit samples.
bool png_read_header(png_structp png, png_infop info, std::FILE* f, bool to_8_bit, png_uint_32* w, png_uint_32* h,
                     int* depth, int* color) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_init_io(png, f);
    png_set_user_limits(png, kMaxImageSide, kMaxImageSide);
    png_read_info(png, info);
    int interlace = 0;
    png_get_IHDR(png, info, w, h, depth, color, &interlace, nullptr, nullptr);
    if (*color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (*color == PNG_COLOR_TYPE_GRAY && *depth < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
    png_set_strip_alpha(png);
    if (*depth == 16 && to_8_bit) png_set_strip_16(png);
    else if (*depth == 16) png_set_swap(png);  // little-endian 16-bit samples, native on x86
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    *depth = png_get_bit_depth(png, info);
    *color = png_get_color_type(png, info);
    return true;
}

bool png_read_rows(png_structp png, png_bytepp rows) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_read_image(png, rows);
    png_read_end(png, nullptr);
    return true;
}

// The IHDR chunk, which the PNG specification requires first.
struct PngHeader {
    long long width = 0, height = 0;
    int bit_depth = 0, color_type = 0;
    bool found = false;
};

PngHeader png_header(std::FILE* f) {
    unsigned char head[26];
    const bool got = std::fread(head, 1, sizeof head, f) == sizeof head;
    std::rewind(f);
    PngHeader h;
    if (!got || std::memcmp(head + 12, "IHDR", 4) != 0) return h;
    const auto be32 = [](const unsigned char* p) {
        return (static_cast<long long>(p[0]) << 24) | (p[1] << 16) | (p[2] << 8) | p[3];
    };
    h = {be32(head + 16), be32(head + 20), head[24], head[25], true};
    return h;
}

int png_channels_in_file(int color_type) {
    switch (color_type) {
    case PNG_COLOR_TYPE_RGB: return 3;
    case PNG_COLOR_TYPE_GRAY_ALPHA: return 2;
    case PNG_COLOR_TYPE_RGB_ALPHA: return 4;
    default: return 1;  // gray, palette
    }
}

// The declared size checked before libpng starts, so that an absurd one gets a clear message
// and no allocation: within the pixel limit, and no more image data than the file can hold
// compressed (deflate expands at most 1032-fold; each row also has a filter byte).
void check_png_header_size(const std::string& path, std::FILE* f) {
    const PngHeader h = png_header(f);
    if (!h.found) return;  // libpng reports the problem
    check_size(path, h.width, h.height);
    const long long row_bits = h.width * png_channels_in_file(h.color_type) * std::max(h.bit_depth, 1);
    const long long raw_bytes = h.height * (1 + (row_bits + 7) / 8);
    const long long file_bytes = detail::regular_file_size(f, path);
    if (raw_bytes > 1032 * file_bytes)
        throw Error(path + ": truncated or corrupt PNG: " + size_text(h.width, h.height) + " needs " +
                    std::to_string(raw_bytes) + " bytes of image data, more than its " + std::to_string(file_bytes) +
                    " bytes can hold");
}

template <typename T>
Decoded<T> read_png(const std::string& path, std::FILE* f) {
    check_png_header_size(path, f);
    PngContext ctx;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &ctx, png_error_handler, png_warning_handler);
    if (!png) throw Error(path + ": out of memory");
    png_infop info = png_create_info_struct(png);
    struct Guard {
        png_structp* png;
        png_infop* info;
        ~Guard() { png_destroy_read_struct(png, info, nullptr); }
    } guard{&png, &info};
    png_uint_32 w = 0, h = 0;
    int depth = 0, color = 0;
    if (!info || !png_read_header(png, info, f, sizeof(T) == 1, &w, &h, &depth, &color))
        throw Error(path + ": corrupt PNG: " + ctx.message);
    check_size(path, w, h);
    const int channels = (color & PNG_COLOR_MASK_COLOR) ? 3 : 1;
    const std::size_t row_bytes = png_get_rowbytes(png, info);
    const std::size_t bytes_per_sample = depth == 16 ? 2 : 1;
    if (row_bytes != std::size_t{w} * channels * bytes_per_sample) throw Error(path + ": unsupported PNG layout");
    Decoded<T> out;
    out.bit_depth = bytes_per_sample == 2 ? 16 : 8;
    out.samples.resize(static_cast<int>(w), static_cast<int>(h), channels);
    std::vector<png_bytep> rows(h);
    if (bytes_per_sample == sizeof(T)) {  // decoded straight into the image
        for (png_uint_32 y = 0; y < h; ++y) rows[y] = reinterpret_cast<png_bytep>(out.samples.row(static_cast<int>(y)));
        if (!png_read_rows(png, rows.data())) throw Error(path + ": corrupt or truncated PNG: " + ctx.message);
        return out;
    }
    std::vector<unsigned char> buffer(row_bytes * h);  // 8-bit samples widened to T
    for (png_uint_32 y = 0; y < h; ++y) rows[y] = buffer.data() + y * row_bytes;
    if (!png_read_rows(png, rows.data())) throw Error(path + ": corrupt or truncated PNG: " + ctx.message);
    std::copy(buffer.begin(), buffer.end(), out.samples.data());
    return out;
}

bool png_write_all(png_structp png, png_infop info, std::FILE* f, png_uint_32 w, png_uint_32 h, int depth,
                   int color, png_bytepp rows) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_init_io(png, f);
    png_set_IHDR(png, info, w, h, depth, color, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 6);
    png_write_info(png, info);
    if (depth == 16) png_set_swap(png);
    png_write_image(png, rows);
    png_write_end(png, nullptr);
    return true;
}

void write_png_bytes(const std::string& path, int width, int height, int channels, int depth,
                     const unsigned char* data) {
    if (width <= 0 || height <= 0) throw Error(path + ": cannot write an empty image");
    if (channels != 1 && channels != 3)
        throw Error(path + ": PNG writer takes 1 or 3 channels, got " + std::to_string(channels));
    AtomicFile file(path);
    PngContext ctx;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &ctx, png_error_handler, png_warning_handler);
    if (!png) throw Error(path + ": out of memory");
    png_infop info = png_create_info_struct(png);
    struct Guard {
        png_structp* png;
        png_infop* info;
        ~Guard() { png_destroy_write_struct(png, info); }
    } guard{&png, &info};
    const std::size_t row_bytes = std::size_t(width) * channels * (depth == 16 ? 2 : 1);
    std::vector<png_bytep> rows(static_cast<std::size_t>(height));
    for (int y = 0; y < height; ++y) rows[y] = const_cast<unsigned char*>(data) + y * row_bytes;
    const int color = channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY;
    if (!info || !png_write_all(png, info, file.stream(), width, height, depth, color, rows.data()))
        throw Error(path + ": PNG write failed: " + ctx.message);
    file.commit();
}

// ---------------------------------------------------------------- JPEG
// TurboJPEG (libjpeg-turbo) decodes as cv::imread does through libjpeg's defaults: the accurate
// integer IDCT (JDCT_ISLOW) and fancy (smooth) chroma upsampling. Any libjpeg warning — data
// ending early, a corrupt scan — is an error (TJFLAG_STOPONWARNING): libjpeg itself only warns,
// and fills what is missing with gray. A progressive file may have at most 500
// scans (TJFLAG_LIMITSCANS), so that a crafted one cannot run for minutes.
constexpr int kJpegDecodeFlags = TJFLAG_ACCURATEDCT | TJFLAG_STOPONWARNING | TJFLAG_LIMITSCANS;

// The largest JPEG file read: four bytes a pixel of the largest image (a JPEG of noise at
// quality 100 holds less than three).
constexpr std::int64_t kMaxJpegFileBytes = 4 * kMaxImagePixels;

struct TjDestroyer {
    void operator()(void* handle) const { tjDestroy(handle); }
};

class JpegDecoder {
public:
    JpegDecoder(const std::string& path, std::FILE* f) : path_(path), handle_(tjInitDecompress()) {
        if (!handle_) throw Error(path + ": cannot start the JPEG decoder: " + tjGetErrorStr2(nullptr));
        const std::int64_t size = detail::regular_file_size(f, path);
        if (size > kMaxJpegFileBytes)
            throw Error(path + ": " + std::to_string(size) + " bytes is more than a JPEG file may hold (" +
                        std::to_string(kMaxJpegFileBytes) + " bytes)");
        bytes_.resize(static_cast<std::size_t>(size));
        if (std::fread(bytes_.data(), 1, bytes_.size(), f) != bytes_.size()) throw Error(path + ": cannot read: truncated file");
        int subsampling = 0;
        if (tjDecompressHeader3(handle_.get(), bytes_.data(), bytes_.size(), &width_, &height_, &subsampling, &colorspace_) != 0)
            throw Error(path + ": corrupt JPEG: " + tjGetErrorStr2(handle_.get()));
        if (width_ <= 0 || height_ <= 0) throw Error(path + ": corrupt JPEG: no frame header (image size) before its end");
        check_size(path, width_, height_);
        if (colorspace_ == TJCS_CMYK || colorspace_ == TJCS_YCCK)
            throw Error(path + ": a CMYK JPEG is not read (save it as RGB or gray)");
    }
    int width() const { return width_; }
    int height() const { return height_; }
    // A gray JPEG decodes to 1 channel, any other (YCbCr, RGB) to RGB.
    int channels() const { return colorspace_ == TJCS_GRAY ? 1 : 3; }

    ImageU8 decode() {
        ImageU8 out(width_, height_, channels());
        const int format = channels() == 1 ? TJPF_GRAY : TJPF_RGB;
        if (tjDecompress2(handle_.get(), bytes_.data(), bytes_.size(), out.data(), width_, 0, height_, format,
                          kJpegDecodeFlags) != 0)
            throw Error(path_ + ": corrupt or truncated JPEG: " + tjGetErrorStr2(handle_.get()));
        return out;
    }

private:
    const std::string& path_;
    std::unique_ptr<void, TjDestroyer> handle_;  // destroyed whether or not the constructor finished
    std::vector<unsigned char> bytes_;
    int width_ = 0, height_ = 0, colorspace_ = 0;
};

template <typename T>
Decoded<T> read_jpeg(const std::string& path, std::FILE* f) {
    JpegDecoder decoder(path, f);
    Decoded<T> out;
    out.bit_depth = 8;
    if constexpr (sizeof(T) == 1) {
        out.samples = decoder.decode();
    } else {
        const ImageU8 bytes = decoder.decode();
        out.samples.resize(bytes.width(), bytes.height(), bytes.channels());
        std::copy(bytes.data(), bytes.data() + bytes.size(), out.samples.data());
    }
    return out;
}

// ---------------------------------------------------------------- PNM
class PnmParser {
public:
    PnmParser(const std::string& path, std::FILE* f) : path_(path), f_(f) {}

    // Next integer, skipping whitespace and '#' comments; `section` ("header" or "data") names
    // the part of the file in error messages.
    long long next_int(const char* what, const char* section = "header") {
        int c = std::fgetc(f_);
        for (;;) {
            while (c != EOF && std::isspace(c)) c = std::fgetc(f_);
            if (c == '#') {
                while (c != EOF && c != '\n') c = std::fgetc(f_);
                continue;
            }
            break;
        }
        if (c == EOF) throw Error(path_ + ": truncated PNM " + section + " (missing " + what + ")");
        if (!std::isdigit(c)) throw Error(path_ + ": corrupt PNM " + section + " (bad " + std::string(what) + ")");
        long long v = 0;
        while (c != EOF && std::isdigit(c)) {
            v = v * 10 + (c - '0');
            if (v > (1LL << 40)) throw Error(path_ + ": corrupt PNM " + section + " (" + what + " too large)");
            c = std::fgetc(f_);
        }
        last_ = c;
        return v;
    }
    int last_char() const { return last_; }

private:
    const std::string& path_;
    std::FILE* f_;
    int last_ = EOF;
};

struct PnmHeader {
    char kind = 0;  // '2', '3', '5' or '6'
    long long width = 0, height = 0, maxval = 0;
    bool ascii() const { return kind == '2' || kind == '3'; }
    int channels() const { return (kind == '3' || kind == '6') ? 3 : 1; }
};

// The header, checked (size within the limits, maxval 1..65535); the file is left at the data.
PnmHeader read_pnm_header(const std::string& path, std::FILE* f, PnmParser& parser) {
    char magic[2];
    if (std::fread(magic, 1, 2, f) != 2) throw Error(path + ": truncated file");
    PnmHeader h;
    h.kind = magic[1];
    h.width = parser.next_int("width");
    h.height = parser.next_int("height");
    h.maxval = parser.next_int("maxval");
    check_size(path, h.width, h.height);
    if (h.maxval < 1 || h.maxval > 65535) throw Error(path + ": invalid PNM maxval " + std::to_string(h.maxval));
    if (!std::isspace(parser.last_char())) throw Error(path + ": corrupt PNM header");
    return h;
}

// Samples as T: 16-bit files keep their high byte in 8-bit samples.
template <typename T>
Decoded<T> read_pnm(const std::string& path, std::FILE* f) {
    PnmParser parser(path, f);
    const PnmHeader header = read_pnm_header(path, f, parser);
    const long long w = header.width, h = header.height, maxval = header.maxval;
    const int channels = header.channels();
    const long long samples = w * h * channels;  // at most 3 · kMaxImagePixels: no overflow
    const int bytes_per_sample = maxval > 255 ? 2 : 1;
    // Binary: 1 or 2 bytes a sample; text: at least a digit and a separator for each but the last.
    check_data_length(path, f, header.ascii() ? 2 * samples - 1 : samples * bytes_per_sample, "PNM");
    Decoded<T> out;
    out.bit_depth = sizeof(T) == 2 && maxval > 255 ? 16 : 8;
    const int shift = sizeof(T) == 1 && maxval > 255 ? 8 : 0;
    out.samples.resize(static_cast<int>(w), static_cast<int>(h), channels);
    const auto store = [&](T* dst, long long v) {
        if (v > maxval) throw Error(path + ": PNM sample " + std::to_string(v) + " exceeds maxval");
        *dst = static_cast<T>(v >> shift);
    };
    if (header.ascii()) {
        T* dst = out.samples.data();
        for (std::size_t i = 0; i < out.samples.size(); ++i) store(dst + i, parser.next_int("sample", "data"));
        return out;
    }
    // Row by row: no second copy of the image.
    const std::size_t per_row = out.samples.stride();
    std::vector<unsigned char> row(per_row * bytes_per_sample);
    for (int y = 0; y < out.samples.height(); ++y) {
        if (std::fread(row.data(), 1, row.size(), f) != row.size()) throw Error(path + ": truncated PNM data");
        T* dst = out.samples.row(y);
        for (std::size_t i = 0; i < per_row; ++i)
            store(dst + i, bytes_per_sample == 2 ? (static_cast<long long>(row[2 * i]) << 8) | row[2 * i + 1] : row[i]);
    }
    return out;
}

template <typename T>
void write_pnm_samples(const std::string& path, const Image<T>& image, int maxval, PnmEncoding encoding) {
    if (image.empty()) throw Error(path + ": cannot write an empty image");
    if (image.channels() != 1 && image.channels() != 3)
        throw Error(path + ": PNM writer takes 1 or 3 channels, got " + std::to_string(image.channels()));
    const bool binary = encoding == PnmEncoding::binary;
    const char kind = image.channels() == 3 ? (binary ? '6' : '3') : (binary ? '5' : '2');
    AtomicFile file(path);
    // Appended piece by piece: g++ 12 warns falsely (-Wrestrict) on "P" + std::string(1, kind).
    std::string header{'P', kind, '\n'};
    header += std::to_string(image.width()) + " " + std::to_string(image.height()) + "\n";
    header += std::to_string(maxval) + "\n";
    file.write(header);
    const std::size_t n = image.size();
    if (binary) {
        std::vector<unsigned char> buf;
        buf.reserve(n * sizeof(T));
        for (std::size_t i = 0; i < n; ++i) {
            const unsigned v = image.data()[i];
            if (sizeof(T) == 2) buf.push_back(static_cast<unsigned char>(v >> 8));
            buf.push_back(static_cast<unsigned char>(v & 0xFF));
        }
        file.write(buf.data(), buf.size());
    } else {
        std::string text;
        const std::size_t per_row = image.stride();
        for (std::size_t i = 0; i < n; ++i) {
            text += std::to_string(static_cast<unsigned>(image.data()[i]));
            text += (i + 1) % per_row == 0 ? '\n' : ' ';
        }
        file.write(text);
    }
    file.commit();
}

// What the file's signature (not its name) says it is; throws for anything but PNG, JPEG or PNM.
enum class ImageFormat { png, jpeg, pnm };

ImageFormat sniff_format(const std::string& path, std::FILE* f) {
    unsigned char sig[8] = {};
    const std::size_t got = std::fread(sig, 1, 8, f);
    if (got == 0 && std::ferror(f)) throw Error(path + ": cannot read: " + std::strerror(errno));
    if (got == 0) throw Error(path + ": empty file");
    std::rewind(f);
    if (got == 8 && png_sig_cmp(sig, 0, 8) == 0) return ImageFormat::png;
    if (got >= 3 && sig[0] == 0xFF && sig[1] == 0xD8 && sig[2] == 0xFF) return ImageFormat::jpeg;  // SOI, then a marker
    if (got >= 2 && sig[0] == 'P' && (sig[1] == '2' || sig[1] == '3' || sig[1] == '5' || sig[1] == '6'))
        return ImageFormat::pnm;
    throw Error(path + ": not a PNG, JPEG, PGM or PPM file (unrecognised signature)");
}

// PNG, JPEG or PNM as samples of type T.
template <typename T>
Decoded<T> read_any_image(const std::string& path) {
    FilePtr f = open_for_reading(path);
    switch (sniff_format(path, f.get())) {
        case ImageFormat::png: return read_png<T>(path, f.get());
        case ImageFormat::jpeg: return read_jpeg<T>(path, f.get());
        case ImageFormat::pnm: break;
    }
    return read_pnm<T>(path, f.get());
}

}  // namespace

DecodedImage read_image(const std::string& path) {
    Decoded<std::uint16_t> d = read_any_image<std::uint16_t>(path);
    return DecodedImage{std::move(d.samples), d.bit_depth};
}

ImageU8 read_image8(const std::string& path) { return std::move(read_any_image<std::uint8_t>(path).samples); }

ImageInfo read_image_info(const std::string& path) {
    FilePtr f = open_for_reading(path);
    const ImageFormat format = sniff_format(path, f.get());
    if (format == ImageFormat::jpeg) {
        const JpegDecoder decoder(path, f.get());
        return {decoder.width(), decoder.height(), decoder.channels(), 8};
    }
    if (format == ImageFormat::pnm) {
        PnmParser parser(path, f.get());
        const PnmHeader h = read_pnm_header(path, f.get(), parser);
        return {static_cast<int>(h.width), static_cast<int>(h.height), h.channels(), h.maxval > 255 ? 16 : 8};
    }
    check_png_header_size(path, f.get());
    const PngHeader h = png_header(f.get());
    if (!h.found) throw Error(path + ": corrupt PNG: its first chunk is not IHDR");
    // As read_image gives it: a palette as RGB, alpha dropped.
    const bool colour = h.color_type == PNG_COLOR_TYPE_RGB || h.color_type == PNG_COLOR_TYPE_RGB_ALPHA ||
                        h.color_type == PNG_COLOR_TYPE_PALETTE;
    return {static_cast<int>(h.width), static_cast<int>(h.height), colour ? 3 : 1, h.bit_depth == 16 ? 16 : 8};
}

ImageInfo check_stereo_pair_files(const std::string& left, const std::string& right, std::int64_t max_pixels) {
    const ImageInfo l = read_image_info(left), r = read_image_info(right);
    if (l.width != r.width || l.height != r.height)
        throw Error(right + ": size " + size_text(r.width, r.height) + " differs from the left image " + left + " (" +
                    size_text(l.width, l.height) + ")");
    if (std::int64_t{l.width} * l.height > max_pixels)
        throw Error(left + ": " + size_text(l.width, l.height) + " is more than the stereo matcher takes (" +
                    std::to_string(max_pixels) + " pixels a view)");
    return l;
}

ImageU8 read_gray8(const std::string& path) { return to_gray(read_image8(path)); }

void write_png(const std::string& path, const ImageU8& image) {
    write_png_bytes(path, image.width(), image.height(), image.channels(), 8, image.data());
}

void write_png(const std::string& path, const ImageU16& image) {
    write_png_bytes(path, image.width(), image.height(), image.channels(), 16,
                    reinterpret_cast<const unsigned char*>(image.data()));
}

void write_pnm(const std::string& path, const ImageU8& image, PnmEncoding encoding) {
    write_pnm_samples(path, image, 255, encoding);
}

void write_pnm(const std::string& path, const ImageU16& image, PnmEncoding encoding) {
    write_pnm_samples(path, image, 65535, encoding);
}

// ---------------------------------------------------------------- PFM
ImageF32 read_pfm(const std::string& path) {
    FilePtr f = open_for_reading(path);
    char magic[3] = {};
    if (std::fread(magic, 1, 2, f.get()) != 2) throw Error(path + ": truncated file");
    if (magic[0] != 'P' || (magic[1] != 'f' && magic[1] != 'F'))
        throw Error(path + ": not a PFM file (expected 'Pf' or 'PF')");
    const int channels = magic[1] == 'F' ? 3 : 1;
    long long w = 0, h = 0;
    double scale = 0;
    if (std::fscanf(f.get(), "%lld %lld %lf", &w, &h, &scale) != 3) throw Error(path + ": corrupt PFM header");
    const int sep = std::fgetc(f.get());
    if (sep == EOF || !std::isspace(sep)) throw Error(path + ": corrupt PFM header");
    check_size(path, w, h);
    if (scale == 0 || !std::isfinite(scale)) throw Error(path + ": invalid PFM scale");
    const bool little = scale < 0;
    check_data_length(path, f.get(), w * h * channels * 4, "PFM");
    ImageF32 out(static_cast<int>(w), static_cast<int>(h), channels);
    const std::size_t per_row = out.stride();
    std::vector<std::uint32_t> row(per_row);
    for (int y = static_cast<int>(h) - 1; y >= 0; --y) {  // PFM rows run bottom-to-top
        if (std::fread(row.data(), 4, per_row, f.get()) != per_row) throw Error(path + ": truncated PFM data");
        float* dst = out.row(y);
        for (std::size_t i = 0; i < per_row; ++i) {
            std::uint32_t v = row[i];
            if (little != (std::endian::native == std::endian::little)) v = __builtin_bswap32(v);
            std::memcpy(&dst[i], &v, 4);
        }
    }
    return out;
}

void write_pfm(const std::string& path, const ImageF32& image) {
    if (image.empty()) throw Error(path + ": cannot write an empty image");
    if (image.channels() != 1 && image.channels() != 3)
        throw Error(path + ": PFM writer takes 1 or 3 channels, got " + std::to_string(image.channels()));
    static_assert(std::endian::native == std::endian::little, "PFM writer assumes a little-endian host");
    AtomicFile file(path);
    file.write(std::string(image.channels() == 3 ? "PF" : "Pf") + "\n" + std::to_string(image.width()) + " " +
               std::to_string(image.height()) + "\n-1.0\n");
    for (int y = image.height() - 1; y >= 0; --y) file.write(image.row(y), image.stride() * sizeof(float));
    file.commit();
}

namespace {

constexpr const char* kDepthTagKind = "depth";

// FNV-1a, 64 bit, of a file's bytes as 16 hex digits: what a tag is checked against.
std::string file_fnv1a64(const std::string& path) {
    const FilePtr f = open_for_reading(path);
    std::uint64_t h = 14695981039346656037ull;
    std::vector<unsigned char> chunk(1 << 16);
    for (;;) {
        const std::size_t got = std::fread(chunk.data(), 1, chunk.size(), f.get());
        for (std::size_t k = 0; k < got; ++k) h = (h ^ chunk[k]) * 1099511628211ull;
        if (got < chunk.size()) break;
    }
    if (std::ferror(f.get())) throw Error(path + ": cannot read: " + std::strerror(errno));
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
    return text;
}

}  // namespace

std::string depth_tag_path(const std::string& pfm_path) { return pfm_path + ".json"; }

void write_depth_pfm(const std::string& path, const ImageF32& depth_mm) {
    if (depth_mm.channels() != 1)
        throw Error(path + ": a depth map has 1 channel (has " + std::to_string(depth_mm.channels()) + ")");
    write_pfm(path, depth_mm);
    const nlohmann::json tag = {{"videt_map", kDepthTagKind},
                                {"unit", "mm"},
                                {"written_by", "videt stereo --depth"},
                                {"meaning", "Z = f*B/d along the rectified optical axis; +inf = unknown"},
                                {"width", depth_mm.width()},
                                {"height", depth_mm.height()},
                                {"pfm_bytes", detail::regular_file_size(path)},
                                {"pfm_fnv1a64", file_fnv1a64(path)}};
    AtomicFile file(depth_tag_path(path));
    file.write(tag.dump(2) + "\n");
    file.commit();
}

bool is_tagged_depth_map(const std::string& path) {
    const std::string tag_path = depth_tag_path(path);
    struct stat st {};
    if (::stat(tag_path.c_str(), &st) != 0) return false;  // no tag: a disparity map (Middlebury's have none)
    const std::int64_t size = detail::input_file_size(tag_path, 1 << 16, "depth tag");
    std::string text(static_cast<std::size_t>(size), '\0');
    {
        const FilePtr f = open_for_reading(tag_path);
        if (std::fread(text.data(), 1, text.size(), f.get()) != text.size()) throw Error(tag_path + ": cannot read");
    }
    const nlohmann::json tag = nlohmann::json::parse(text, nullptr, false);
    if (!tag.is_object() || !tag.contains("videt_map")) return false;  // another program's file, not a videt tag
    if (tag["videt_map"] != kDepthTagKind) throw Error(tag_path + ": unknown videt_map (expected \"depth\")");
    // The tag holds for the very bytes it was written with; a PFM replaced since is not guessed at.
    const auto bytes = tag.find("pfm_bytes");
    const auto hash = tag.find("pfm_fnv1a64");
    if (bytes == tag.end() || hash == tag.end() || !bytes->is_number_integer() || !hash->is_string() ||
        *bytes != detail::regular_file_size(path) || *hash != file_fnv1a64(path))
        throw Error(path + ": its tag " + tag_path +
                    " (videt stereo --depth) marks a depth map, but not this file's data; remove the tag if " + path +
                    " is a disparity map");
    return true;
}

void check_not_depth_map(const std::string& path) {
    if (is_tagged_depth_map(path))
        throw Error(path + ": is a depth map (mm), written by videt stereo --depth (tag " + depth_tag_path(path) +
                    "); give the disparity map (videt stereo -o)");
}

ImageF32 read_disparity(const std::string& path, double disparity_scale) {
    char magic[3] = {0, 0, 0};
    {
        const FilePtr f = open_for_reading(path);
        if (std::fread(magic, 1, 3, f.get()) < 2) throw Error(path + ": empty or truncated file");
    }
    if (magic[0] == 'P' && (magic[1] == 'f' || magic[1] == 'F')) {
        check_not_depth_map(path);
        ImageF32 map = read_pfm(path);
        if (map.channels() != 1)
            throw Error(path + ": the disparity map must have 1 channel (has " + std::to_string(map.channels()) + ")");
        return map;
    }
    if (static_cast<unsigned char>(magic[0]) == 0xFF && static_cast<unsigned char>(magic[1]) == 0xD8 &&
        static_cast<unsigned char>(magic[2]) == 0xFF)
        throw Error(path + ": a JPEG is not read as a disparity map (its lossy coding changes the values): give a PFM, PNG or PNM");
    if (!(disparity_scale > 0.0) || !std::isfinite(disparity_scale))
        throw ParameterError("disparity_scale",
                             path + ": not a PFM; a PNG/PNM disparity map needs a scale > 0 (disparity = value / scale)");
    const DecodedImage decoded = read_image(path);
    if (decoded.samples.channels() != 1) throw Error(path + ": a PNG/PNM disparity map must be gray (1 channel)");
    ImageF32 map(decoded.samples.width(), decoded.samples.height(), 1);
    const double inv = 1.0 / disparity_scale;
    for (std::size_t k = 0; k < map.size(); ++k) {
        const std::uint16_t v = decoded.samples.data()[k];
        map.data()[k] = v == 0 ? std::numeric_limits<float>::infinity() : static_cast<float>(v * inv);
    }
    return map;
}

}  // namespace videt
