// Image reading and writing: round trips of every format and depth, the byte layout of what is
// written (checked independently of our reader), gray conversion, and every kind of bad input.
#include "videt/image_io.hpp"

#include <gtest/gtest.h>
#include <png.h>

#include <array>
#include <csetjmp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "scratch_dir.hpp"
#include "videt/error.hpp"

namespace {

namespace fs = std::filesystem;
using videt::ImageF32;
using videt::ImageU16;
using videt::ImageU8;
using videt::PnmEncoding;

const std::string kStereoDir = std::string(VIDET_DATA_DIR) + "/stereo";

std::vector<unsigned char> read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<unsigned char>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

void write_text(const std::string& path, const std::string& text) {
    write_bytes(path, std::vector<unsigned char>(text.begin(), text.end()));
}

// Asymmetric test images: every sample differs, so a flip, transpose or channel swap shows.
ImageU8 pattern8(int w, int h, int channels) {
    ImageU8 image(w, h, channels);
    for (std::size_t i = 0; i < image.size(); ++i) image.data()[i] = static_cast<std::uint8_t>((i * 37 + 11) % 256);
    return image;
}

ImageU16 pattern16(int w, int h, int channels) {
    ImageU16 image(w, h, channels);
    for (std::size_t i = 0; i < image.size(); ++i)
        image.data()[i] = static_cast<std::uint16_t>((i * 7919 + 0x0102) % 65536);
    image.data()[0] = 0x0102;  // distinct high and low bytes: a byte-order error shows
    image.data()[1] = 65535;
    if (image.size() > 2) image.data()[2] = 0;
    return image;
}

// Reads a PNG with libpng and no transformation: rows exactly as stored (16-bit big endian).
struct RawPng {
    png_uint_32 width = 0, height = 0;
    int bit_depth = 0, color_type = 0;
    std::vector<std::vector<unsigned char>> rows;
};

bool read_raw_png_rows(png_structp png, png_infop info, std::FILE* f, RawPng* out) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_init_io(png, f);
    png_read_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
    out->width = png_get_image_width(png, info);
    out->height = png_get_image_height(png, info);
    out->bit_depth = png_get_bit_depth(png, info);
    out->color_type = png_get_color_type(png, info);
    png_bytepp rows = png_get_rows(png, info);
    const std::size_t row_bytes = png_get_rowbytes(png, info);
    for (png_uint_32 y = 0; y < out->height; ++y) out->rows.emplace_back(rows[y], rows[y] + row_bytes);
    return true;
}

RawPng read_raw_png(const std::string& path) {
    RawPng raw;
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw std::runtime_error("cannot open " + path);
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    const bool ok = read_raw_png_rows(png, info, f, &raw);
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    if (!ok) throw std::runtime_error("libpng could not read " + path);
    return raw;
}

// CRC-32 of PNG chunks (ISO 3309, as in the PNG specification's sample code).
std::uint32_t png_crc(const unsigned char* data, std::size_t n) {
    std::uint32_t crc = 0xFFFFFFFFu;
    for (std::size_t i = 0; i < n; ++i) {
        crc ^= data[i];
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return crc ^ 0xFFFFFFFFu;
}

void put_be32(std::vector<unsigned char>& out, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<unsigned char>(v >> shift));
}

std::uint32_t get_be32(const unsigned char* p) {
    return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

void append_chunk(std::vector<unsigned char>& png, const char type[4], const std::vector<unsigned char>& data) {
    put_be32(png, static_cast<std::uint32_t>(data.size()));
    std::vector<unsigned char> typed(type, type + 4);
    typed.insert(typed.end(), data.begin(), data.end());
    png.insert(png.end(), typed.begin(), typed.end());
    put_be32(png, png_crc(typed.data(), typed.size()));
}

template <typename Fn>
std::string error_message(Fn&& fn) {
    try {
        fn();
    } catch (const videt::Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected videt::Error";
    return "";
}

// The error names the file and fits on one line.
template <typename Fn>
void expect_error_naming(Fn&& fn, const std::string& path, const std::string& problem = "") {
    const std::string message = error_message(fn);
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(problem), std::string::npos) << "expected '" << problem << "' in: " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

std::vector<std::string> folder_entries(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
    return names;
}

// ---------------------------------------------------------------- round trips

TEST(ImageIo, PngRoundTrip8BitGrayAndRgb) {
    ScratchDir dir;
    for (int channels : {1, 3}) {
        SCOPED_TRACE(channels);
        const ImageU8 image = pattern8(13, 7, channels);
        const std::string path = dir.file("p8_" + std::to_string(channels) + ".png");
        videt::write_png(path, image);
        const videt::DecodedImage decoded = videt::read_image(path);
        EXPECT_EQ(decoded.bit_depth, 8);
        ASSERT_EQ(decoded.samples.width(), 13);
        ASSERT_EQ(decoded.samples.height(), 7);
        ASSERT_EQ(decoded.samples.channels(), channels);
        for (std::size_t i = 0; i < image.size(); ++i) ASSERT_EQ(decoded.samples.data()[i], image.data()[i]) << i;
        EXPECT_EQ(videt::read_image8(path), image);

        const RawPng raw = read_raw_png(path);  // independent reader: the file holds these rows
        EXPECT_EQ(raw.bit_depth, 8);
        EXPECT_EQ(raw.color_type, channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY);
        ASSERT_EQ(raw.rows.size(), 7u);
        for (int y = 0; y < 7; ++y)
            EXPECT_EQ(0, std::memcmp(raw.rows[y].data(), image.row(y), image.stride())) << "row " << y;
    }
}

TEST(ImageIo, PngRoundTrip16BitGrayAndRgb) {
    ScratchDir dir;
    for (int channels : {1, 3}) {
        SCOPED_TRACE(channels);
        const ImageU16 image = pattern16(11, 5, channels);
        const std::string path = dir.file("p16_" + std::to_string(channels) + ".png");
        videt::write_png(path, image);
        const videt::DecodedImage decoded = videt::read_image(path);
        EXPECT_EQ(decoded.bit_depth, 16);
        EXPECT_EQ(decoded.samples, image);

        // Stored big endian, as the PNG specification requires.
        const RawPng raw = read_raw_png(path);
        EXPECT_EQ(raw.bit_depth, 16);
        EXPECT_EQ(raw.color_type, channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY);
        ASSERT_EQ(raw.rows.size(), 5u);
        for (int y = 0; y < 5; ++y)
            for (std::size_t i = 0; i < image.stride(); ++i) {
                const unsigned stored = (unsigned(raw.rows[y][2 * i]) << 8) | raw.rows[y][2 * i + 1];
                ASSERT_EQ(stored, image.row(y)[i]) << "row " << y << " sample " << i;
            }
        // As 8 bit: the high byte.
        const ImageU8 eight = videt::read_image8(path);
        EXPECT_EQ(eight.data()[0], 0x01);
        EXPECT_EQ(eight.data()[1], 0xFF);
        for (std::size_t i = 0; i < image.size(); ++i) ASSERT_EQ(eight.data()[i], image.data()[i] >> 8);
    }
}

struct PnmCase {
    int channels;
    PnmEncoding encoding;
    const char* magic;
};
constexpr std::array<PnmCase, 4> kPnmCases{{{1, PnmEncoding::ascii, "P2"},
                                            {3, PnmEncoding::ascii, "P3"},
                                            {1, PnmEncoding::binary, "P5"},
                                            {3, PnmEncoding::binary, "P6"}}};

TEST(ImageIo, PnmRoundTripAllKinds8Bit) {
    ScratchDir dir;
    for (const PnmCase& c : kPnmCases) {
        SCOPED_TRACE(c.magic);
        const ImageU8 image = pattern8(9, 6, c.channels);
        const std::string path = dir.file(std::string(c.magic) + "_8.pnm");
        videt::write_pnm(path, image, c.encoding);
        const auto bytes = read_bytes(path);
        ASSERT_GE(bytes.size(), 2u);
        EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 2), c.magic);
        const videt::DecodedImage decoded = videt::read_image(path);
        EXPECT_EQ(decoded.bit_depth, 8);
        ASSERT_EQ(decoded.samples.channels(), c.channels);
        ASSERT_EQ(decoded.samples.width(), 9);
        ASSERT_EQ(decoded.samples.height(), 6);
        for (std::size_t i = 0; i < image.size(); ++i) ASSERT_EQ(decoded.samples.data()[i], image.data()[i]) << i;
        if (c.encoding == PnmEncoding::binary) {  // samples are the file's tail, in order
            ASSERT_GE(bytes.size(), image.size());
            EXPECT_EQ(0, std::memcmp(bytes.data() + bytes.size() - image.size(), image.data(), image.size()));
        }
    }
}

TEST(ImageIo, PnmRoundTripAllKinds16Bit) {
    ScratchDir dir;
    for (const PnmCase& c : kPnmCases) {
        SCOPED_TRACE(c.magic);
        const ImageU16 image = pattern16(7, 4, c.channels);
        const std::string path = dir.file(std::string(c.magic) + "_16.pnm");
        videt::write_pnm(path, image, c.encoding);
        const videt::DecodedImage decoded = videt::read_image(path);
        EXPECT_EQ(decoded.bit_depth, 16);
        EXPECT_EQ(decoded.samples, image);
        const auto bytes = read_bytes(path);
        const std::string text(bytes.begin(), bytes.end());
        EXPECT_NE(text.find("65535"), std::string::npos);  // maxval
        if (c.encoding == PnmEncoding::binary) {  // big endian, most significant byte first
            const std::size_t data = bytes.size() - 2 * image.size();
            EXPECT_EQ(bytes[data], 0x01);
            EXPECT_EQ(bytes[data + 1], 0x02);
        }
    }
}

TEST(ImageIo, PnmHeaderWithCommentsAndSmallMaxval) {
    ScratchDir dir;
    const std::string path = dir.file("comments.pgm");
    write_text(path, "P2\n# a comment\n3 # width\n2\n# maxval next\n15\n0 1 2\n13 14 15\n");
    const videt::DecodedImage d = videt::read_image(path);
    ASSERT_EQ(d.samples.width(), 3);
    ASSERT_EQ(d.samples.height(), 2);
    EXPECT_EQ(d.bit_depth, 8);
    EXPECT_EQ(d.samples(2, 0), 2);
    EXPECT_EQ(d.samples(0, 1), 13);
    EXPECT_EQ(d.samples(2, 1), 15);
}

TEST(ImageIo, PfmRoundTripOneAndThreeChannelsWithInfinity) {
    ScratchDir dir;
    for (int channels : {1, 3}) {
        SCOPED_TRACE(channels);
        ImageF32 image(5, 3, channels);
        for (std::size_t i = 0; i < image.size(); ++i) image.data()[i] = 0.25f * static_cast<float>(i) - 1.0f;
        image(1, 1, 0) = std::numeric_limits<float>::infinity();
        image(4, 2, channels - 1) = -std::numeric_limits<float>::infinity();
        image(0, 0, 0) = 1e-30f;
        const std::string path = dir.file("map" + std::to_string(channels) + ".pfm");
        videt::write_pfm(path, image);
        const ImageF32 back = videt::read_pfm(path);
        ASSERT_EQ(back.width(), 5);
        ASSERT_EQ(back.height(), 3);
        ASSERT_EQ(back.channels(), channels);
        EXPECT_EQ(0, std::memcmp(back.data(), image.data(), image.size() * sizeof(float)));  // bit-exact
        EXPECT_TRUE(std::isinf(back(1, 1, 0)) && back(1, 1, 0) > 0);
    }
}

TEST(ImageIo, PfmStoresRowsBottomToTopLittleEndian) {
    ScratchDir dir;
    ImageF32 image(3, 2, 1);
    const float top[3] = {1.0f, 2.0f, 3.0f};
    const float bottom[3] = {-4.5f, std::numeric_limits<float>::infinity(), 6.25f};
    for (int x = 0; x < 3; ++x) {
        image(x, 0) = top[x];
        image(x, 1) = bottom[x];
    }
    const std::string path = dir.file("orient.pfm");
    videt::write_pfm(path, image);
    const auto bytes = read_bytes(path);
    const std::string header = "Pf\n3 2\n-1.0\n";
    ASSERT_EQ(bytes.size(), header.size() + 6 * sizeof(float));
    EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + header.size()), header);
    float stored[6];
    for (int i = 0; i < 6; ++i) {  // decode little endian explicitly, whatever the host
        const unsigned char* p = bytes.data() + header.size() + 4 * i;
        const std::uint32_t bits = p[0] | (std::uint32_t(p[1]) << 8) | (std::uint32_t(p[2]) << 16) |
                                   (std::uint32_t(p[3]) << 24);
        std::memcpy(&stored[i], &bits, 4);
    }
    for (int x = 0; x < 3; ++x) {
        EXPECT_EQ(stored[x], bottom[x]) << "the first stored row is the image's bottom row";
        EXPECT_EQ(stored[3 + x], top[x]);
    }
}

TEST(ImageIo, PfmReadsBigEndianFiles) {
    ScratchDir dir;
    const std::string path = dir.file("big.pfm");
    std::vector<unsigned char> bytes;
    const std::string header = "Pf\n2 1\n1.0\n";  // positive scale: big endian
    bytes.assign(header.begin(), header.end());
    for (float v : {1.5f, -2.0f}) {
        std::uint32_t bits;
        std::memcpy(&bits, &v, 4);
        put_be32(bytes, bits);
    }
    write_bytes(path, bytes);
    const ImageF32 map = videt::read_pfm(path);
    EXPECT_EQ(map(0, 0), 1.5f);
    EXPECT_EQ(map(1, 0), -2.0f);
}

TEST(ImageIo, RgbToGrayUsesBt601Weights) {
    ImageU8 rgb(5, 1, 3);
    const std::uint8_t colours[5][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 255}, {10, 200, 30}};
    for (int x = 0; x < 5; ++x)
        for (int c = 0; c < 3; ++c) rgb(x, 0, c) = colours[x][c];
    const ImageU8 gray = videt::to_gray(rgb);
    ASSERT_EQ(gray.channels(), 1);
    EXPECT_EQ(gray(0, 0), 77);   // (77 * 255 + 128) >> 8
    EXPECT_EQ(gray(1, 0), 149);  // (150 * 255 + 128) >> 8
    EXPECT_EQ(gray(2, 0), 29);   // (29 * 255 + 128) >> 8
    EXPECT_EQ(gray(3, 0), 255);
    EXPECT_EQ(gray(4, 0), (77 * 10 + 150 * 200 + 29 * 30 + 128) >> 8);
    const ImageU8 one = pattern8(4, 3, 1);
    EXPECT_EQ(videt::to_gray(one), one);
    EXPECT_THROW(videt::to_gray(ImageU8(2, 2, 2)), videt::Error);
}

TEST(ImageIo, ReadGray8ConvertsRgbAndDeepFiles) {
    ScratchDir dir;
    const ImageU8 rgb = pattern8(6, 4, 3);
    videt::write_png(dir.file("rgb.png"), rgb);
    EXPECT_EQ(videt::read_gray8(dir.file("rgb.png")), videt::to_gray(rgb));
    videt::write_pnm(dir.file("rgb.ppm"), rgb);
    EXPECT_EQ(videt::read_gray8(dir.file("rgb.ppm")), videt::to_gray(rgb));
    ImageU16 deep(2, 1, 1);
    deep(0, 0) = 0xAB12;
    deep(1, 0) = 0x00FF;
    videt::write_png(dir.file("deep.png"), deep);
    const ImageU8 gray = videt::read_gray8(dir.file("deep.png"));
    EXPECT_EQ(gray(0, 0), 0xAB);
    EXPECT_EQ(gray(1, 0), 0x00);
}

TEST(ImageIo, ReadsBundledMiddleburyFiles) {
    const auto left = videt::read_image8(kStereoDir + "/teddy/left.png");
    EXPECT_EQ(left.width(), 450);
    EXPECT_EQ(left.height(), 375);
    EXPECT_EQ(left.channels(), 3);
    const videt::DecodedImage gt = videt::read_image(kStereoDir + "/teddy/gt.png");
    EXPECT_EQ(gt.bit_depth, 8);
    EXPECT_EQ(gt.samples.channels(), 1);
    const RawPng raw = read_raw_png(kStereoDir + "/teddy/gt.png");
    for (int y : {0, 100, 374})
        for (int x : {0, 200, 449}) EXPECT_EQ(gt.samples(x, y), raw.rows[y][x]);
}

// ---------------------------------------------------------------- bad input

TEST(ImageIo, MissingEmptyAndUnknownFiles) {
    ScratchDir dir;
    const std::string missing = dir.file("missing.png");
    expect_error_naming([&] { videt::read_image(missing); }, missing, "cannot open");
    expect_error_naming([&] { videt::read_pfm(missing); }, missing, "cannot open");
    const std::string empty = dir.file("empty.png");
    write_text(empty, "");
    expect_error_naming([&] { videt::read_image(empty); }, empty, "empty");
    expect_error_naming([&] { videt::read_pfm(empty); }, empty);
    const std::string gif = dir.file("picture.png");
    write_text(gif, "GIF89a\x01\x00\x01\x00");
    expect_error_naming([&] { videt::read_image(gif); }, gif, "signature");
    expect_error_naming([&] { videt::read_pfm(gif); }, gif, "PFM");
    const std::string bitmap = dir.file("bitmap.pbm");  // P1/P4 bitmaps are not supported
    write_text(bitmap, "P1\n2 2\n0 1 1 0\n");
    expect_error_naming([&] { videt::read_image(bitmap); }, bitmap);
    expect_error_naming([&] { videt::read_image(dir.path().string()); }, dir.path().string(), "cannot read");
}

TEST(ImageIo, TruncatedPngThrows) {
    ScratchDir dir;
    const auto bytes = read_bytes(kStereoDir + "/teddy/left.png");
    ASSERT_GT(bytes.size(), 1000u);
    const std::string half = dir.file("half.png");
    write_bytes(half, std::vector<unsigned char>(bytes.begin(), bytes.begin() + bytes.size() / 2));
    expect_error_naming([&] { videt::read_image(half); }, half);
    const std::string header_only = dir.file("header_only.png");  // signature and part of IHDR
    write_bytes(header_only, std::vector<unsigned char>(bytes.begin(), bytes.begin() + 20));
    expect_error_naming([&] { videt::read_image(header_only); }, header_only);
}

// Offset of the first IDAT chunk (its length field) in a PNG file's bytes.
std::size_t first_idat(const std::vector<unsigned char>& bytes) {
    std::size_t pos = 8;
    while (pos + 12 <= bytes.size()) {
        if (std::memcmp(&bytes[pos + 4], "IDAT", 4) == 0) return pos;
        pos += 12 + get_be32(&bytes[pos]);
    }
    throw std::runtime_error("no IDAT chunk");
}

TEST(ImageIo, CorruptPngIdatThrows) {
    ScratchDir dir;
    const auto original = read_bytes(kStereoDir + "/teddy/gt.png");
    const std::size_t idat = first_idat(original);
    const std::uint32_t length = get_be32(&original[idat]);
    ASSERT_GT(length, 16u);

    // Bytes flipped in the compressed data: whichever check fires first (inflate, row filter
    // or the chunk CRC), the read fails with an error naming the file.
    auto data_flipped = original;
    for (std::size_t i = 0; i < 4; ++i) data_flipped[idat + 8 + length / 2 + i] ^= 0x5A;
    const std::string flipped_path = dir.file("corrupt_data.png");
    write_bytes(flipped_path, data_flipped);
    expect_error_naming([&] { videt::read_image(flipped_path); }, flipped_path, "PNG");

    // The data intact but its stored CRC wrong: the CRC check catches it.
    auto crc_flipped = original;
    crc_flipped[idat + 8 + length] ^= 0x01;
    const std::string crc_path = dir.file("corrupt_crc.png");
    write_bytes(crc_path, crc_flipped);
    expect_error_naming([&] { videt::read_image(crc_path); }, crc_path, "CRC");
}

TEST(ImageIo, TruncatedPnmAndPfmDataThrow) {
    ScratchDir dir;
    const std::string p5 = dir.file("short.pgm");
    write_text(p5, "P5\n4 4\n255\n0123456789");
    expect_error_naming([&] { videt::read_image(p5); }, p5, "truncated");
    const std::string p6 = dir.file("short16.ppm");
    write_text(p6, "P6\n2 2\n65535\n012345678901234567890");  // 21 of 24 bytes
    expect_error_naming([&] { videt::read_image(p6); }, p6, "truncated");
    const std::string p2 = dir.file("short.pgm.txt");
    write_text(p2, "P2\n3 2\n255\n1 2 3\n4 5\n");
    expect_error_naming([&] { videt::read_image(p2); }, p2, "truncated PNM data");
    const std::string header = dir.file("header.pgm");
    write_text(header, "P5\n4 ");
    expect_error_naming([&] { videt::read_image(header); }, header, "truncated PNM header");
    const std::string big_sample = dir.file("sample.pgm");
    write_text(big_sample, "P2\n2 1\n100\n50 101\n");
    expect_error_naming([&] { videt::read_image(big_sample); }, big_sample, "maxval");
    const std::string maxval = dir.file("maxval.pgm");
    write_text(maxval, "P5\n1 1\n70000\nab");
    expect_error_naming([&] { videt::read_image(maxval); }, maxval, "maxval");
    const std::string pfm = dir.file("short.pfm");
    write_text(pfm, "Pf\n2 2\n-1.0\n0123456789");  // 10 of 16 bytes
    expect_error_naming([&] { videt::read_pfm(pfm); }, pfm, "truncated");
    const std::string pfm_header = dir.file("header.pfm");
    write_text(pfm_header, "Pf\n2 x\n");
    expect_error_naming([&] { videt::read_pfm(pfm_header); }, pfm_header, "header");
}

TEST(ImageIo, AbsurdDeclaredSizesThrowBeforeReading) {
    ScratchDir dir;
    const std::string pgm = dir.file("huge.pgm");
    write_text(pgm, "P5\n100000 100000\n255\n");
    expect_error_naming([&] { videt::read_image(pgm); }, pgm, "100000x100000");
    const std::string ascii = dir.file("huge_ascii.pgm");
    write_text(ascii, "P2\n20000 20000\n255\n0 0 0\n");
    expect_error_naming([&] { videt::read_image(ascii); }, ascii, "20000x20000");
    const std::string pfm = dir.file("huge.pfm");
    write_text(pfm, "Pf\n100000 100000\n-1.0\n");
    expect_error_naming([&] { videt::read_pfm(pfm); }, pfm, "100000x100000");
    // Within the limits but far longer than the file: refused before allocating the image.
    const std::string long_pgm = dir.file("long.pgm");
    write_text(long_pgm, "P5\n8000 8000\n65535\n0123");
    expect_error_naming([&] { videt::read_image(long_pgm); }, long_pgm, "truncated PNM data");
    const std::string long_pfm = dir.file("long.pfm");
    write_text(long_pfm, "PF\n8000 8000\n-1.0\n0123");
    expect_error_naming([&] { videt::read_pfm(long_pfm); }, long_pfm, "truncated PFM data");
    const std::string zero = dir.file("zero.pgm");
    write_text(zero, "P5\n0 10\n255\n");
    expect_error_naming([&] { videt::read_image(zero); }, zero, "0x10");

    // A valid PNG header (correct CRCs) declaring 20000x20000, and no image data.
    std::vector<unsigned char> png{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    std::vector<unsigned char> ihdr;
    put_be32(ihdr, 20000);
    put_be32(ihdr, 20000);
    ihdr.insert(ihdr.end(), {8, 0, 0, 0, 0});  // 8-bit gray, deflate, no filter method, no interlace
    append_chunk(png, "IHDR", ihdr);
    append_chunk(png, "IEND", {});
    const std::string huge_png = dir.file("huge.png");
    write_bytes(huge_png, png);
    expect_error_naming([&] { videt::read_image(huge_png); }, huge_png, "20000x20000");
}

TEST(ImageIo, FailedWriteLeavesNoFile) {
    ScratchDir dir;
    const ImageU8 gray = pattern8(4, 4, 1);
    const std::string nowhere = dir.file("no_such_folder/out.png");
    expect_error_naming([&] { videt::write_png(nowhere, gray); }, nowhere);
    expect_error_naming([&] { videt::write_pnm(dir.file("no_such_folder/out.pgm"), gray); }, "out.pgm");
    expect_error_naming([&] { videt::write_pfm(dir.file("no_such_folder/out.pfm"), ImageF32(2, 2, 1)); }, "out.pfm");
    EXPECT_FALSE(fs::exists(dir.path() / "no_such_folder"));

    // The target is a folder: the temporary file is written, the rename fails, nothing is left.
    const fs::path folder = dir.path() / "taken";
    fs::create_directories(folder);
    expect_error_naming([&] { videt::write_png(folder.string(), gray); }, folder.string());
    expect_error_naming([&] { videt::write_pfm(folder.string(), ImageF32(2, 2, 1)); }, folder.string());
    EXPECT_TRUE(fs::is_directory(folder));
    EXPECT_EQ(folder_entries(dir.path()), std::vector<std::string>{"taken"});

    // Images the writers cannot store: an error, and no file under the name.
    expect_error_naming([&] { videt::write_png(dir.file("two.png"), ImageU8(3, 3, 2)); }, "two.png");
    expect_error_naming([&] { videt::write_png(dir.file("empty.png"), ImageU8()); }, "empty.png");
    expect_error_naming([&] { videt::write_pnm(dir.file("two.pgm"), ImageU16(3, 3, 2)); }, "two.pgm");
    expect_error_naming([&] { videt::write_pfm(dir.file("two.pfm"), ImageF32(3, 3, 2)); }, "two.pfm");
    EXPECT_EQ(folder_entries(dir.path()), std::vector<std::string>{"taken"});

    // A good write replaces an existing file as a whole.
    const std::string out = dir.file("out.png");
    write_text(out, "old contents");
    videt::write_png(out, gray);
    EXPECT_EQ(videt::read_image8(out), gray);
    EXPECT_EQ(folder_entries(dir.path()).size(), 2u);
}

}  // namespace

// ---------------------------------------------------------------- JPEG
// (Pixel for pixel against cv::imread: test_image_io_opencv.cpp.) The seeds in fuzz/seeds/image
// were made by TurboJPEG's tjCompress2 at quality 90 from a 61x45 gradient and checker picture,
// one per chroma subsampling, one progressive, one CMYK; gray.jpg from a 61x45 sine pattern;
// gray_bad_huffman.jpg is that pattern compressed by a handle that had just written a
// progressive colour file (TurboJPEG 2.1 kept its scan script): a scan libjpeg warns about.
namespace jpeg {

const std::string kSample = std::string(VIDET_DATA_DIR) + "/calibration/opencv-stereo-sample/left01.jpg";
const std::string kSeeds = std::string(VIDET_SOURCE_DIR) + "/fuzz/seeds/image";

TEST(ImageIoJpeg, ToldBySignatureNotByName) {
    ScratchDir dir;
    const auto bytes = read_bytes(kSample);
    for (const char* name : {"no_extension", "named.png", "named.pgm"}) {
        write_bytes(dir.file(name), bytes);
        const ImageU8 image = videt::read_image8(dir.file(name));
        EXPECT_EQ(image.width(), 640) << name;
        EXPECT_EQ(image.height(), 480) << name;
        EXPECT_EQ(image.channels(), 1) << name;
    }
    EXPECT_EQ(videt::read_image8(dir.file("no_extension")), videt::read_image8(kSample));
}

TEST(ImageIoJpeg, HeaderDepthAndChannelsAsEveryReaderGivesThem) {
    for (const std::string& path : {kSample, kSeeds + "/gray.jpg", kSeeds + "/rgb420.jpg", kSeeds + "/rgb444.jpg"}) {
        const videt::ImageInfo info = videt::read_image_info(path);
        const ImageU8 image = videt::read_image8(path);
        EXPECT_EQ(info.width, image.width()) << path;
        EXPECT_EQ(info.height, image.height()) << path;
        EXPECT_EQ(info.channels, image.channels()) << path;
        EXPECT_EQ(info.bit_depth, 8) << path;
        const videt::DecodedImage deep = videt::read_image(path);  // 8-bit samples, widened
        EXPECT_EQ(deep.bit_depth, 8);
        ASSERT_EQ(deep.samples.width(), image.width());
        ASSERT_EQ(deep.samples.height(), image.height());
        ASSERT_EQ(deep.samples.channels(), image.channels());
        for (std::size_t k = 0; k < image.size(); ++k) ASSERT_EQ(deep.samples.data()[k], image.data()[k]) << path << " " << k;
        // Gray: a colour JPEG through to_gray, as a PNG of the same pixels would be.
        EXPECT_EQ(videt::read_gray8(path), videt::to_gray(image)) << path;
    }
    EXPECT_EQ(videt::read_image_info(kSeeds + "/rgb420.jpg").channels, 3);
    EXPECT_EQ(videt::read_image_info(kSeeds + "/gray.jpg").channels, 1);
    EXPECT_EQ(videt::read_image_info(kSeeds + "/rgb420.jpg").width, 61);
}

TEST(ImageIoJpeg, TruncatedFileIsAnErrorNotAGrayFilledPicture) {
    ScratchDir dir;
    const auto bytes = read_bytes(kSample);
    ASSERT_GT(bytes.size(), 10000u);
    // Cut in the entropy-coded data, at its end (EOI lost) and within the header.
    for (const std::size_t keep : {bytes.size() / 2, bytes.size() * 9 / 10, bytes.size() - 2, std::size_t{300}, std::size_t{3}}) {
        const std::string path = dir.file("cut_" + std::to_string(keep) + ".jpg");
        write_bytes(path, std::vector<unsigned char>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(keep)));
        expect_error_naming([&] { videt::read_image8(path); }, path, "JPEG");
        expect_error_naming([&] { videt::read_gray8(path); }, path, "JPEG");
    }
}

TEST(ImageIoJpeg, CorruptDataIsAnError) {
    ScratchDir dir;
    const auto original = read_bytes(kSample);
    // Bytes of the entropy-coded data replaced by a marker that does not belong there.
    auto marker = original;
    marker[original.size() / 2] = 0xFF;
    marker[original.size() / 2 + 1] = 0xC4;  // DHT in the middle of the scan
    const std::string marker_path = dir.file("marker.jpg");
    write_bytes(marker_path, marker);
    expect_error_naming([&] { videt::read_image8(marker_path); }, marker_path, "JPEG");
    // A frame header whose size is zero.
    auto no_size = original;
    for (std::size_t k = 2; k + 8 < no_size.size(); ++k)
        if (no_size[k] == 0xFF && no_size[k + 1] == 0xC0) {
            no_size[k + 5] = no_size[k + 6] = 0;  // height
            break;
        }
    const std::string size_path = dir.file("no_size.jpg");
    write_bytes(size_path, no_size);
    expect_error_naming([&] { videt::read_image8(size_path); }, size_path, "JPEG");
    expect_error_naming([&] { videt::read_image_info(size_path); }, size_path, "JPEG");
    // The signature, then text.
    const std::string junk = dir.file("junk.jpg");
    write_text(junk, "\xFF\xD8\xFFnot a JPEG at all, only its first three bytes");
    expect_error_naming([&] { videt::read_image8(junk); }, junk, "JPEG");
    // A scan libjpeg decodes with a warning only (a picture of garbage): refused.
    const std::string bad_huffman = kSeeds + "/gray_bad_huffman.jpg";
    expect_error_naming([&] { videt::read_image8(bad_huffman); }, bad_huffman, "Corrupt JPEG data");
}

TEST(ImageIoJpeg, CmykIsRefusedClearly) {
    const std::string path = kSeeds + "/cmyk.jpg";
    expect_error_naming([&] { videt::read_image8(path); }, path, "CMYK");
    expect_error_naming([&] { videt::read_image_info(path); }, path, "CMYK");
}

TEST(ImageIoJpeg, ADisparityMapIsNeverReadFromAJpeg) {
    expect_error_naming([&] { videt::read_disparity(kSample, 4.0); }, kSample, "lossy");
}

}  // namespace jpeg
