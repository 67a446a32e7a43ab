// Inputs cannot crash or exhaust (issue 12, part 2): crafted bad files and options for every
// loader — PNG, PNM, PFM, PLY relief, device JSON, path file, scene.json, image pairs, videos —
// and for the options that size things (--crop-px, --raster-spacing-mm, --width-mm). Each runs
// the `videt` command under a 2 GB address-space limit (a giant allocation fails the test: it
// would print "internal error", exit 3) and must end with exit code 1 or 2, exactly one stderr
// line that names the file (and key or line) or the option, and its folder exactly as before:
// inputs byte-identical, no output and no `.part` created. Then the library-level checks: checked
// arithmetic, the JSON key path, crop parsing, the path limits and the one-walk path sampling.
#include <gtest/gtest.h>

#include <cstdlib>
#include <png.h>
#include <sys/stat.h>
#include <zlib.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "core/checked.hpp"
#include "core/json_file.hpp"
#include "scratch_dir.hpp"
#include "videt/error.hpp"
#include "videt/haptics/user/exploration_path.hpp"
#include "videt/image_io.hpp"
#include "videt/relief/relief_input.hpp"

#ifdef VIDET_TEST_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#endif

namespace {

namespace fs = std::filesystem;
using videt::test::data_path;

// An address-space limit that the command's own libraries leave about 300 MB under: a case run
// under it shows that a large declared size is refused before it is allocated.
constexpr int kTightKb = 700000;
using videt::test::read_text;

// ---------------------------------------------------------------- crafted files

void write_bytes(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

std::string le32f(float v) {
    std::string s(4, '\0');
    std::memcpy(s.data(), &v, 4);
    return s;
}

// A binary PLY in videt's layout (x, y, z floats first), `extra` property lines after them.
std::string ply_text(const std::string& count, const std::vector<std::array<float, 3>>& vertices,
                     const std::string& extra_properties = "", const std::string& format = "binary_little_endian") {
    std::string s = "ply\nformat " + format + " 1.0\nelement vertex " + count +
                    "\nproperty float x\nproperty float y\nproperty float z\n" + extra_properties + "end_header\n";
    for (const auto& v : vertices) s += le32f(v[0]) + le32f(v[1]) + le32f(v[2]);
    return s;
}

// A PNG of zeros written row by row (never the whole image in memory): big sizes stay small.
void write_zero_png(const fs::path& p, int w, int h, int depth) {
    std::FILE* f = std::fopen(p.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, f);
    png_set_IHDR(png, info, w, h, depth, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 9);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);  // (libpng would try all five filters on every row)
    png_write_info(png, info);
    std::vector<unsigned char> row(static_cast<std::size_t>(w) * depth / 8, 0);
    for (int y = 0; y < h; ++y) png_write_row(png, row.data());
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
}

std::string be32(std::uint32_t v) { return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; }

std::string png_chunk(const std::string& type, const std::string& data) {
    const std::string body = type + data;
    const auto crc = static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()), body.size()));
    return be32(static_cast<std::uint32_t>(data.size())) + body + be32(crc);
}

// A PNG's signature and IHDR chunk declaring w x h (8-bit gray, or as given), then `tail` (no
// valid image data).
std::string png_header_only(std::uint32_t w, std::uint32_t h, const std::string& tail, char depth = 8, char colour = 0) {
    return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", be32(w) + be32(h) + std::string{depth, colour, 0, 0, 0}) +
           tail;
}

// A well-formed PNG declaring w x h whose one IDAT holds only 100 bytes of (deflated) rows:
// libpng reads its header happily, and the image data runs out only while it is decoded.
std::string png_short_of_data(std::uint32_t w, std::uint32_t h, char depth, char colour) {
    const std::string rows(100, '\0');
    std::string packed(compressBound(rows.size()), '\0');
    uLongf packed_size = packed.size();
    compress(reinterpret_cast<Bytef*>(packed.data()), &packed_size, reinterpret_cast<const Bytef*>(rows.data()), rows.size());
    packed.resize(packed_size);
    return png_header_only(w, h, png_chunk("IDAT", packed) + png_chunk("IEND", ""), depth, colour);
}

std::string teddy_left_half() {
    const std::string bytes = read_text(data_path("stereo/teddy/left.png"));
    return bytes.substr(0, bytes.size() / 2);
}

// ---------------------------------------------------------------- running a bad case

// Every file under `dir` with its bytes (a FIFO or folder is listed without contents).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        files[fs::relative(e.path(), dir).string()] = e.is_regular_file() ? read_text(e.path()) : "<not a file>";
    return files;
}

class BadInput : public ::testing::Test {
protected:
    fs::path in(const std::string& name) const { return scratch_.path() / "in" / name; }
    std::string file(const std::string& name, const std::string& bytes) const {
        write_bytes(in(name), bytes);
        return in(name).string();
    }
    std::string out(const std::string& name) const { return in(name).string(); }
    void SetUp() override {
        fs::create_directories(scratch_.path() / "in");
        fs::create_directories(scratch_.path() / "cap");
    }

    // Runs `videt ARGS` under an address-space limit (2 GB; the command itself maps about 400 MB
    // of libraries); it must fail with one stderr line that holds every one of `names`, leaving
    // the input folder exactly as it was.
    void expect_refused(const std::string& args, const std::vector<std::string>& names, int limit_kb = 2000000) const {
        SCOPED_TRACE(args);
        const auto before = snapshot(scratch_.path() / "in");
        // (timeout: a reader that waits on a FIFO fails the case instead of hanging the suite)
#if VIDET_SANITIZED
        // AddressSanitizer maps terabytes of shadow memory, so an address-space limit would stop
        // every run: its own limits stand in (a larger allocation or resident size is a report).
        const std::string asan = std::getenv("ASAN_OPTIONS") ? std::getenv("ASAN_OPTIONS") + std::string(":") : "";
        const std::string limited = "ASAN_OPTIONS=" + asan + "max_allocation_size_mb=" + std::to_string(limit_kb / 1000) +
                                    ":hard_rss_limit_mb=" + std::to_string(limit_kb / 1000 + 500) + " timeout 120 " VIDET_CLI;
#else
        const std::string limited = "ulimit -v " + std::to_string(limit_kb) + " && timeout 60 " VIDET_CLI;
#endif
        const auto r = videt::test::run_program(limited, args, scratch_.path() / "cap");
        EXPECT_TRUE(r.exit_code == 1 || r.exit_code == 2) << "exit " << r.exit_code << ": " << r.err;
        EXPECT_EQ(r.err_lines(), 1) << r.err;
        EXPECT_EQ(r.err.rfind("videt: error: ", 0), 0u) << r.err;
        EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
        for (const std::string& name : names) EXPECT_NE(r.err.find(name), std::string::npos) << "not named: " << name << "\n" << r.err;
        EXPECT_EQ(snapshot(scratch_.path() / "in"), before) << "the folder changed (an output, a .part, an input)";
    }

    // The same command without the limits and checks, for what else its message says.
    videt::test::CliResult run(const std::string& args) const {
        return videt::test::run_cli(args, scratch_.path() / "cap");
    }

    const std::string teddy_ = data_path("stereo/teddy/gt.png");
    const std::string explore_ = " --seconds 0.6 --trace ";  // then the trace's path

private:
    ScratchDir scratch_;
};

// ---------------------------------------------------------------- images

TEST_F(BadInput, TruncatedAndOversizedPngsAreRefusedBeforeDecoding) {
    const std::string right = data_path("stereo/teddy/right.png");
    const std::string half = file("half.png", teddy_left_half());
    expect_refused("stereo " + half + " " + right + " -o " + out("d.pfm"), {half});
    const std::string declared = file("declared.png", png_header_only(8192, 8192, std::string(100, 'x')));
    expect_refused("stereo " + declared + " " + right + " -o " + out("d.pfm"), {declared, "truncated"});
    // 8192 x 8192 16-bit RGB (400 MB decoded) in 60 bytes: refused from the file's size, under a
    // limit that allocating it would break.
    const std::string rgb16 = file("rgb16.png", png_short_of_data(8192, 8192, 16, 2));
    expect_refused("relief " + rgb16 + " --disparity-scale 4 -o " + out("m.ply"), {rgb16, "truncated"}, kTightKb);
    const std::string wide = file("wide.png", png_header_only(16385, 4, ""));
    expect_refused("stereo " + wide + " " + right + " -o " + out("d.pfm"), {wide, "exceeds the limit"});
    const std::string ihdr_only = file("ihdr.png", png_header_only(64, 48, ""));
    expect_refused("relief " + ihdr_only + " --disparity-scale 4 -o " + out("m.ply"), {ihdr_only});
}

TEST_F(BadInput, AHugeImagePairIsRefusedFromItsHeaders) {
    // 16384 x 16384 (2^28 pixels, ~260 KB each): the old code ran it for 16 s into a 1 GB PFM.
    write_zero_png(in("left.png"), 16384, 16384, 8);
    fs::copy_file(in("left.png"), in("right.png"));
    expect_refused("stereo " + in("left.png").string() + " " + in("right.png").string() + " -o " + out("d.pfm"),
                   {in("left.png").string(), "exceeds the limit"});
    // 8192 x 8192: a readable image, but more than the matcher takes.
    fs::create_directories(in("l"));
    fs::create_directories(in("r"));
    write_zero_png(in("l/0.png"), 8192, 8192, 8);
    fs::copy_file(in("l/0.png"), in("r/0.png"));
    expect_refused("stereo " + in("l/0.png").string() + " " + in("r/0.png").string() + " -o " + out("d.pfm"),
                   {in("l/0.png").string(), "more than the stereo matcher takes"});
    expect_refused("run --simulated --seconds 0.2 --source pairs:" + in("l").string() + "," + in("r").string(),
                   {in("l/0.png").string(), "more than the stereo matcher takes"});
}

// A right view whose header is valid and whose image data is garbage: decoded, it would fail as
// a corrupt PNG; the size mismatch must be reported first, from the header alone.
std::string big_undecodable_png() { return png_header_only(8192, 8192, std::string(100000, '\x55')); }

TEST_F(BadInput, AStillStereoImageWithViewsTooLargeIsRefusedFromItsHeader) {
    // 16384 x 4096 side by side (two 8192 x 4096 views) and 8192 x 8192 interlaced, neither of
    // which would decode: refused from the header, naming the file.
    const std::string sbs = file("sbs.png", png_header_only(16384, 4096, std::string(100000, '\x55')));
    expect_refused("run --simulated --seconds 0.2 --source sbs:" + sbs, {sbs, "more than the stereo matcher takes"});
    const std::string interlaced = file("interlaced.png", png_header_only(8192, 8192, std::string(100000, '\x55')));
    expect_refused("run --simulated --seconds 0.2 --source interlaced:" + interlaced,
                   {interlaced, "more than the stereo matcher takes"});
}

TEST_F(BadInput, ARunWhoseViewsMakeTooLargeAReliefNamesItsSource) {
    // 2100 x 2100 views: within the matcher's limit, beyond a relief's 2^22 grid points.
    fs::create_directories(in("l"));
    fs::create_directories(in("r"));
    write_zero_png(in("l/0.png"), 2100, 2100, 8);
    fs::copy_file(in("l/0.png"), in("r/0.png"));
    expect_refused("run --simulated --seconds 0.2 --source pairs:" + in("l").string() + "," + in("r").string(),
                   {in("l").string(), "grid points"});
    expect_refused("run --simulated --seconds 0.2 --source synthetic:person --synthetic-size 3000x2000",
                   {"synthetic:person", "grid points"});
}

TEST_F(BadInput, ASizeMismatchIsReportedBeforeTheSecondImageIsDecoded) {
    const std::string right = file("right.png", big_undecodable_png());
    const std::string left = data_path("stereo/teddy/left.png");
    expect_refused("stereo " + left + " " + right + " -o " + out("d.pfm"), {right, "differs from the left image"});
    fs::create_directories(in("l"));
    fs::create_directories(in("r"));
    fs::copy_file(left, in("l/0.png"));
    fs::copy_file(right, in("r/0.png"));
    expect_refused("run --simulated --seconds 0.2 --source pairs:" + in("l").string() + "," + in("r").string(),
                   {in("r/0.png").string(), "differs"});
}

TEST_F(BadInput, AStereoReliefLargerThanTheReliefLimitIsRefusedBeforeMatching) {
    // 2100 x 2100 views (4.4 M pixels, more than a relief's 2^22 grid points) that would not
    // even decode: --relief is refused from the headers.
    const std::string left = file("left.png", png_header_only(2100, 2100, std::string(8000, '\x55')));
    const std::string right = file("right.png", png_header_only(2100, 2100, std::string(8000, '\x55')));
    expect_refused("stereo " + left + " " + right + " -o " + out("d.pfm") + " --relief " + out("m.ply"), {"--relief"});
}

TEST_F(BadInput, PnmHeadersThatTheDataCannotBackAreRefused) {
    const std::string right = data_path("stereo/teddy/right.png");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"short.pgm", "P5\n1000 1000\n255\n0123456789"},
        {"huge.pgm", "P5\n16384 16384\n255\n" + std::string(64, '\0')},
        {"toobig.pgm", "P5\n16385 16384\n255\n"},
        {"digits.pgm", "P5\n99999999999999999999999 2\n255\n"},
        {"maxval.ppm", "P6\n2 2\n70000\n" + std::string(24, '\0')},
        {"text.pgm", "P2\n3 2\n255\n1 2 3\n4 5\n"},
        {"negative.pgm", "P5\n-4 4\n255\n" + std::string(16, '\0')},
    };
    for (const auto& [name, bytes] : cases) {
        const std::string p = file(name, bytes);
        expect_refused("stereo " + p + " " + right + " -o " + out("d.pfm"), {p});
    }
    // 8192 x 8192 16-bit RGB (400 MB as samples) declared over 64 bytes.
    const std::string p = file("declared.ppm", "P6\n8192 8192\n65535\n" + std::string(64, '\0'));
    expect_refused("relief " + p + " --disparity-scale 4 -o " + out("m.ply"), {p, "truncated"}, kTightKb);
}

TEST_F(BadInput, PfmHeadersThatTheDataCannotBackAreRefused) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"short.pfm", "Pf\n1000 1000\n-1.0\n0123456789"},
        {"huge.pfm", "Pf\n16384 16384\n-1.0\n" + std::string(64, '\0')},
        {"scale.pfm", "Pf\n2 2\nnan\n" + std::string(16, '\0')},
        {"sign.pfm", "Pf\n-2 2\n-1.0\n" + std::string(16, '\0')},
        {"colour.pfm", "PF\n2 2\n-1.0\n" + std::string(48, '\0')},
        {"one.pfm", "Pf\n1 1\n-1.0\n" + le32f(5.0f)},  // a valid PFM too small for a relief
    };
    for (const auto& [name, bytes] : cases) {
        const std::string p = file(name, bytes);
        expect_refused("relief " + p + " -o " + out("m.ply"), {p});
        expect_refused("explore " + p + explore_ + out("t.csv"), {p});
    }
    // 8192 x 8192 RGB floats (800 MB) declared over 64 bytes.
    const std::string declared = file("declared.pfm", "PF\n8192 8192\n-1.0\n" + std::string(64, '\0'));
    expect_refused("relief " + declared + " -o " + out("m.ply"), {declared, "truncated"}, kTightKb);
    // The relief grid limit: a 4096 x 4096 map (64 MB) at step 1, 2^24 points.
    std::string big = "Pf\n4096 4096\n-1.0\n";
    big += std::string(4096 * 4096 * 4, '\0');
    const std::string p = file("big.pfm", big);
    expect_refused("relief " + p + " -o " + out("m.ply"), {p, "grid points"});
}

TEST_F(BadInput, AFolderOrAFifoIsRefusedAsAnInputWithoutWaiting) {
    fs::create_directories(in("folder.png"));
    expect_refused("relief " + in("folder.png").string() + " --disparity-scale 4 -o " + out("m.ply"),
                   {in("folder.png").string()});
    // A FIFO nobody writes to: opening it would wait forever.
    for (const char* name : {"fifo.pfm", "fifo.json", "fifo.txt", "fifo.png"}) ASSERT_EQ(::mkfifo(in(name).c_str(), 0600), 0);
    const std::string fifo_pfm = in("fifo.pfm").string();
    expect_refused("relief " + fifo_pfm + " -o " + out("m.ply"), {fifo_pfm, "not a regular file"});
    expect_refused("explore " + fifo_pfm + explore_ + out("t.csv"), {fifo_pfm, "not a regular file"});
    const std::string device = in("fifo.json").string(), path = in("fifo.txt").string(), png = in("fifo.png").string();
    expect_refused("explore " + teddy_ + " --disparity-scale 4 --device " + device + explore_ + out("t.csv"), {device});
    expect_refused("explore " + teddy_ + " --disparity-scale 4 --path " + path + explore_ + out("t.csv"), {path});
    expect_refused("stereo " + png + " " + png + " -o " + out("d.pfm"), {png, "not a regular file"});
}

// ---------------------------------------------------------------- PLY reliefs

TEST_F(BadInput, PlyModelsWhoseDeclaredSizesDoNotFitAreRefused) {
    const std::vector<std::array<float, 3>> square = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
    std::string wide_props;
    for (int k = 0; k < 190; ++k) wide_props += "property double p" + std::to_string(k) + "\n";
    const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
        // 4 KB holding 16 vertices' worth of a 1532-byte stride: the old reader asked for 411 GB.
        {"stride.ply", ply_text("4000000", square, wide_props), "truncated"},
        {"count.ply", ply_text("268435456", square), "vertex count"},
        {"count_limit.ply", ply_text("4194304", square), "truncated"},
        {"count_text.ply", ply_text("1e9", square), "vertex count"},
        {"count_negative.ply", ply_text("-4", square), "vertex count"},
        // Four vertices spanning a 16384 x 16384 grid: the old reader took 3.2 GB.
        {"grid.ply", ply_text("4", {{0, 0, 1}, {163.83f, 0, 1}, {0, 163.83f, 1}, {0.01f, 0.01f, 1}}), "grid"},
        {"span.ply", ply_text("4", {{0, 0, 1}, {1e30f, 0, 1}, {0, 1e30f, 1}, {0.01f, 0.01f, 1}}), "grid"},
        // A vertex just below 0 on a fine grid: the old reader wrote before its height grid.
        {"below.ply", ply_text("4", {{-0.001f, 0, 1}, {0.0002f, 0, 1}, {0, 0.0002f, 1}, {0.0002f, 0.0002f, 1}}), "grid"},
        {"nan.ply", ply_text("4", {{0, 0, NAN}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}}), "vertex 0"},
        {"ascii.ply", ply_text("4", {}, "", "ascii"), "binary"},
        {"face_first.ply", "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
                           "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
         "first"},
        {"no_end.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4\n", "header"},
    };
    for (const auto& [name, bytes, problem] : cases) {
        const std::string p = file(name, bytes);
        expect_refused("explore " + p + explore_ + out("t.csv"), {p, problem});
    }
}

TEST_F(BadInput, APlyReliefTooTallIsBlamedOnItsFileNotOnHeightMm) {
    const std::string p = file("tall.ply", ply_text("4", {{0, 0, 1000}, {100, 0, 0}, {0, 100, 0}, {100, 100, 0}}));
    expect_refused("explore " + p + explore_ + out("t.csv"), {p, "top of the device workspace"});
    const auto r = run("explore " + p + explore_ + out("t.csv"));
    EXPECT_EQ(r.err.find("--height-mm"), std::string::npos) << r.err;
}

// ---------------------------------------------------------------- device JSON

TEST_F(BadInput, DeviceFilesNameTheFileAndTheKey) {
    const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
        {"overflow.json", R"({"pid": {"kp": 1e999}})", "pid.kp"},
        {"overflow_array.json", R"({"anchors_mm": [[-200, 60, 100], [80, 1e999, 100]]})", "anchors_mm[1][1]"},
        {"negative_overflow.json", R"({"tension_max_n": -1e400})", "tension_max_n"},
        {"text.json", R"({"pid": {"kp": "high"}})", "pid.kp"},
        {"object.json", R"({"motor": 5})", "motor"},
        {"fraction.json", R"({"encoder": {"counts_per_rev": 1.5}})", "encoder.counts_per_rev"},
        {"huge_int.json", R"({"encoder": {"counts_per_rev": 99999999999999999999999}})", "encoder.counts_per_rev"},
        {"array.json", R"([1, 2, 3])", "JSON object"},
        {"newline_key.json", "{\"pid\\nkp\": 1}", "pid?kp"},
        {"syntax.json", R"({"pid": {"kp": 1,}})", "not valid JSON"},
        {"empty.json", "", "not valid JSON"},
        {"big.json", "{\"name\": \"" + std::string(2 << 20, 'a') + "\"}", "bytes"},
    };
    for (const auto& [name, text, key] : cases) {
        const std::string p = file(name, text);
        expect_refused("explore " + teddy_ + " --disparity-scale 4 --device " + p + explore_ + out("t.csv"), {p, key});
    }
    fs::create_directories(in("folder.json"));
    expect_refused("explore " + teddy_ + " --disparity-scale 4 --device " + in("folder.json").string() + explore_ +
                       out("t.csv"),
                   {in("folder.json").string()});
}

// ---------------------------------------------------------------- paths and their density

TEST_F(BadInput, PathFilesTooLongOrTooLargeAreRefused) {
    std::string many;
    many.reserve(12 * 1000001);
    for (int k = 0; k <= 1000000; ++k) many += k % 2 ? "20 30\n" : "100 60\n";
    const std::string p = file("many.txt", many);
    expect_refused("explore " + teddy_ + " --disparity-scale 4 --path " + p + explore_ + out("t.csv"), {p + ":1000001"});
    const std::string big = file("big.txt", "10 10\n");
    fs::resize_file(big, (64 << 20) + 1);  // sparse: the size alone refuses it
    expect_refused("explore " + teddy_ + " --disparity-scale 4 --path " + big + explore_ + out("t.csv"), {big, "bytes"});
    const std::string bad = file("bad.txt", "10 10\n20 x\n");
    expect_refused("explore " + teddy_ + " --disparity-scale 4 --path " + bad + explore_ + out("t.csv"), {bad + ":2"});
}

TEST_F(BadInput, RastersTooDenseAndEndlessLinesAreRefused) {
    for (const char* spacing : {"1e-4", "1e-9", "0.05", "1e-300"})
        expect_refused("explore " + teddy_ + " --disparity-scale 4 --raster-spacing-mm " + std::string(spacing) + explore_ +
                           out("t.csv"),
                       {"--raster-spacing-mm"});
    expect_refused("explore " + teddy_ + " --disparity-scale 4 --path line:0,0,1e308,-1e308" + explore_ + out("t.csv"),
                   {"--path"});
}

TEST_F(BadInput, AReliefTooWideIsBlamedOnWidthMmNotOnPath) {
    expect_refused("explore " + teddy_ + " --disparity-scale 4 --width-mm 1e6" + explore_ + out("t.csv"), {"--width-mm"});
    const auto r = run("explore " + teddy_ + " --disparity-scale 4 --width-mm 1e6" + explore_ + out("t.csv"));
    EXPECT_EQ(r.err.find("--path"), std::string::npos) << r.err;
}

// ---------------------------------------------------------------- crop

TEST_F(BadInput, CropRegionsThatOverflowAreAClearError) {
    for (const char* crop : {"2147483647,0,2,2", "0,2147483647,2,2", "0,0,2147483647,2147483647", "1,1,2147483647,2",
                             "99999999999,0,2,2", "-1,0,2,2", "0,0,1,1", "1,2,3", "1,2,3,4,5", "a,b,c,d"})
        expect_refused("explore " + teddy_ + " --disparity-scale 4 --crop-px " + std::string(crop) + explore_ + out("t.csv"),
                       {"--crop-px"});
}

// ---------------------------------------------------------------- scene.json

TEST_F(BadInput, SceneFilesNameTheFileAndTheKey) {
    const std::string teddy = data_path("stereo/teddy/");
    const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
        {"overflow", R"({"name": "s", "gt_scale": 1e999, "max_disparity": 10})", "gt_scale"},
        {"huge_max", R"({"name": "s", "gt_scale": 4, "max_disparity": 1e10})", "max_disparity"},
        {"over_4000", R"({"name": "s", "gt_scale": 4, "max_disparity": 99999})", "max_disparity"},
        {"too_wide", R"({"name": "s", "gt_scale": 4, "max_disparity": 3000})", "max_disparity"},  // teddy is 450 wide
        {"newline_name", R"({"name": "a\nb", "gt_scale": 4, "max_disparity": 10})", "name"},
        {"nested", R"({"name": "s", "gt_scale": 4, "max_disparity": 10, "x": [[[[1e999]]]]})", "x[0][0][0][0]"},
        {"big", "{\"name\": \"s\", \"gt_scale\": 4, \"max_disparity\": 10, \"pad\": \"" + std::string(2 << 20, ' ') + "\"}",
         "bytes"},
    };
    for (const auto& [name, text, key] : cases) {
        const fs::path root = in("scenes_" + name), scene = root / "s";
        fs::create_directories(scene);
        for (const char* image : {"left.png", "right.png", "gt.png"}) fs::copy_file(teddy + image, scene / image);
        write_bytes(scene / "scene.json", text);
        expect_refused("eval --scenes " + root.string(), {(scene / "scene.json").string(), key});
    }
}

TEST_F(BadInput, ASceneWhoseViewsDifferIsRefusedBeforeDecoding) {
    const fs::path scene = in("scenes/s");
    fs::create_directories(scene);
    const std::string teddy = data_path("stereo/teddy/");
    for (const char* image : {"left.png", "gt.png"}) fs::copy_file(teddy + image, scene / image);
    write_bytes(scene / "right.png", big_undecodable_png());
    write_bytes(scene / "scene.json", R"({"name": "s", "gt_scale": 4, "max_disparity": 53})");
    expect_refused("eval --scenes " + in("scenes").string(), {(scene / "right.png").string(), "differs"});
}

// ---------------------------------------------------------------- videos (the OpenCV adapter)

#ifdef VIDET_TEST_OPENCV
TEST_F(BadInput, ATruncatedOrFakeVideoGivesVidetsLineOnly) {
    const fs::path video = in("whole.avi");
    {
        cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(128, 48), false);
        ASSERT_TRUE(writer.isOpened());
        for (int k = 0; k < 20; ++k) writer.write(cv::Mat(48, 128, CV_8UC1, cv::Scalar(10 * k)));
    }
    const std::string whole = read_text(video);
    fs::remove(video);
    const std::string cut = file("cut.avi", whole.substr(0, 300));  // the header, no frame
    expect_refused("run --simulated --seconds 0.2 --source sbs:" + cut, {cut});
    // Cut in its frames: it opens, gives the frames it has, and the run ends there; nothing but
    // videt's own lines on stderr (FFmpeg would print its decoder's complaints).
    const std::string part = file("part.avi", whole.substr(0, whole.size() * 6 / 10));
    const auto r = run("run --simulated --seconds 2 --source sbs:" + part);
    EXPECT_EQ(r.err.find("["), std::string::npos) << r.err;
    EXPECT_LE(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.exit_code, 3) << r.err;
    const std::string fake = file("fake.avi", "RIFF\x10\0\0\0AVI LIST" + std::string(64, '\x7f'));
    expect_refused("run --simulated --seconds 0.2 --source sbs:" + fake, {fake});
    const std::string text = file("text.mp4", "not a video at all\n");
    expect_refused("run --simulated --seconds 0.2 --source sbs:" + text, {text});
    // One 16384 x 4096 frame: two 8192 x 4096 views, more than the matcher takes.
    const fs::path wide = in("wide.avi");
    {
        cv::VideoWriter writer(wide.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(16384, 4096), false);
        ASSERT_TRUE(writer.isOpened());
        writer.write(cv::Mat(4096, 16384, CV_8UC1, cv::Scalar(0)));
    }
    expect_refused("run --simulated --seconds 0.2 --source sbs:" + wide.string(),
                   {wide.string(), "more than the stereo matcher takes"});
}
#endif

// ---------------------------------------------------------------- library-level checks

TEST(CheckedArithmetic, OverflowIsReportedNotWrapped) {
    using namespace videt::detail;
    std::int64_t r = 0;
    EXPECT_TRUE(checked_mul(1 << 20, 1 << 20, r));
    EXPECT_EQ(r, std::int64_t{1} << 40);
    EXPECT_FALSE(checked_mul(std::int64_t{1} << 32, std::int64_t{1} << 31, r));
    EXPECT_FALSE(checked_mul(INT64_MIN, -1, r));
    EXPECT_FALSE(checked_add(INT64_MAX, 1, r));
    EXPECT_TRUE(checked_add(INT64_MAX - 1, 1, r));
    EXPECT_TRUE(checked_product({16384, 16384, 3, 4}, r));
    EXPECT_EQ(r, std::int64_t{3} << 30);
    EXPECT_FALSE(checked_product({4000000, 1532, 1 << 20, 1 << 20}, r));
    EXPECT_TRUE(span_fits(0, 10, 10));
    EXPECT_FALSE(span_fits(1, 10, 10));
    EXPECT_FALSE(span_fits(2147483647, 2, 450));
    EXPECT_FALSE(span_fits(INT64_MAX, INT64_MAX, INT64_MAX));
    EXPECT_FALSE(span_fits(-1, 2, 10));
    EXPECT_FALSE(span_fits(0, -1, 10));
    EXPECT_TRUE(rounded_within(16383.6, 0, 16384, r));
    EXPECT_EQ(r, 16384);
    EXPECT_FALSE(rounded_within(16384.6, 0, 16384, r));
    EXPECT_FALSE(rounded_within(1e300, 0, 16384, r));
    EXPECT_FALSE(rounded_within(NAN, 0, 16384, r));
    EXPECT_FALSE(rounded_within(-INFINITY, -10, 10, r));
    EXPECT_TRUE(rounded_within(-9.6, -10, 10, r));
    EXPECT_EQ(r, -10);
}

TEST(JsonKeyPath, TheFailingKeyIsNamedAtEveryDepth) {
    const ScratchDir dir;
    const auto error_of = [&](const std::string& text) {
        const std::string p = dir.file("f.json");
        write_bytes(p, text);
        try {
            videt::detail::read_json_file(p, 1 << 20, "test file", true);
        } catch (const videt::Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(error_of(R"({"a": {"b": 1e999}})").find("f.json: a.b: number overflow"), std::string::npos);
    EXPECT_NE(error_of(R"({"a": [1, 2, {"c": [0, 1e999]}]})").find(": a[2].c[1]: "), std::string::npos);
    EXPECT_NE(error_of(R"({"a": 1, "b": [1e999]})").find(": b[0]: "), std::string::npos);
    EXPECT_NE(error_of(R"([[1], [2, 3], 1e999])").find(": [2]: "), std::string::npos);
    EXPECT_NE(error_of(R"({"a": {"b": 1}, "c": 1e999})").find(": c: "), std::string::npos);
    EXPECT_NE(error_of(R"({"a": tru})").find(": a: not valid JSON"), std::string::npos);
    EXPECT_NE(error_of("").find("f.json: not valid JSON"), std::string::npos);
    EXPECT_EQ(error_of(R"({"a": [1, {"b": 2}], "c": "d"})"), "no error");
}

TEST(CropOption, ParsesFourIntsAndNothingElse) {
    EXPECT_EQ(videt::relief::parse_crop("1,2,3,4"), (std::array<int, 4>{1, 2, 3, 4}));
    EXPECT_EQ(videt::relief::parse_crop("2147483647,0,2,2")[0], 2147483647);
    for (const char* bad : {"2147483648,0,2,2", "1,2,3", "1,2,3,4,", "1,2,3,4x", "1.5,2,3,4", "", ",,,"})
        EXPECT_THROW(videt::relief::parse_crop(bad), videt::ParameterError) << bad;
}

TEST(PathLimits, RasterDensityAndPointCountAreBounded) {
    using videt::haptics::ExplorationPath;
    EXPECT_NO_THROW(ExplorationPath::raster(0, 0, 100, 100, videt::haptics::kMinRasterSpacingMm));
    for (double spacing : {0.09, 1e-4, 1e-9, 0.0, -1.0, double(NAN), double(INFINITY)})
        EXPECT_THROW(ExplorationPath::raster(0, 0, 100, 100, spacing), videt::ParameterError) << spacing;
    // 0.1 mm over 60 km of height: more lines than the point limit allows.
    EXPECT_THROW(ExplorationPath::raster(0, 0, 100, 6e4, 0.1), videt::ParameterError);
    std::vector<videt::haptics::Vec2> points(static_cast<std::size_t>(videt::haptics::kMaxPathPoints) + 1);
    for (std::size_t k = 0; k < points.size(); ++k) points[k] = {double(k % 2), double(k)};
    EXPECT_THROW(ExplorationPath{points}, videt::Error);
    EXPECT_THROW(ExplorationPath::line({0, 0}, {1e308, -1e308}), videt::Error);
}

// The path's sampling walks it once and visits exactly the points the old loop of binary
// searches did (`at(len * k / (n - 1))`, n = len / step + 1), so the exploration traces stay.
TEST(PathSampling, OneWalkVisitsWhatTheBinarySearchesFound) {
    using videt::haptics::ExplorationPath;
    using videt::haptics::Vec2;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 150.0);
    std::vector<ExplorationPath> paths = {ExplorationPath::raster(5, 5, 155, 128, 20), ExplorationPath::line({1, 2}, {3, 4})};
    for (int n : {2, 3, 17, 500}) {
        std::vector<Vec2> pts;
        for (int k = 0; k < n; ++k) {
            pts.emplace_back(u(rng), u(rng));
            if (k % 5 == 2) pts.push_back(pts.back());  // repeated points: zero-length segments
        }
        paths.emplace_back(pts);
    }
    for (const ExplorationPath& path : paths) {
        for (double step : {0.5, 0.37, 7.0}) {
            const double len = path.length_mm();
            const int n = std::max(2, static_cast<int>(len / step) + 1);
            std::vector<Vec2> expected, got;
            for (int k = 0; k < n; ++k) expected.push_back(path.at(len * k / (n - 1)));
            path.for_each_sample(step, std::int64_t{1} << 20, [&](const Vec2& p) { got.push_back(p); });
            ASSERT_EQ(got.size(), expected.size());
            for (std::size_t k = 0; k < got.size(); ++k) ASSERT_EQ(got[k], expected[k]) << k;  // bit for bit
        }
    }
    // A path longer than the cap: max_samples spread evenly, then every point of the path.
    const ExplorationPath long_path = ExplorationPath::raster(0, 0, 1000, 1000, 1);
    std::int64_t visits = 0;
    long_path.for_each_sample(0.5, 1000, [&](const Vec2&) { ++visits; });
    EXPECT_EQ(visits, 1000 + static_cast<std::int64_t>(long_path.points().size()));
}

}  // namespace
