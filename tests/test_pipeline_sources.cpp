// Stereo sources behind one interface (image pairs, still side-by-side and interlaced images),
// their errors, and the lock-free latest-value publication.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "videt/error.hpp"
#include "videt/image_io.hpp"
#include "videt/realtime/latest_value.hpp"
#include "videt/pipeline/source.hpp"

using namespace videt;
using namespace videt::pipeline;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("videt_sources_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

ImageU8 pattern_image(int w, int h, int seed) {
    ImageU8 im(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) im(x, y) = static_cast<std::uint8_t>((x * 7 + y * 13 + seed * 31) & 255);
    return im;
}

std::string error_of(const std::string& spec, SourceOptions o = {}) {
    try {
        open_source(spec, o);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(ImagePairs, PatternAndFolderGiveEveryFrameThenEnd) {
    const fs::path d = fresh_dir("pairs");
    fs::create_directories(d / "L");
    fs::create_directories(d / "R");
    for (int k = 1; k <= 3; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "%03d.png", k);
        write_png((d / "L" / name).string(), pattern_image(40, 30, k));
        write_png((d / "R" / name).string(), pattern_image(40, 30, k + 10));
    }
    for (const std::string& spec : {"pairs:" + (d / "L" / "%03d.png").string() + "," + (d / "R" / "%03d.png").string(),
                                     "pairs:" + (d / "L").string() + "," + (d / "R").string()}) {
        auto source = open_source(spec, {});
        EXPECT_EQ(source->width(), 40);
        EXPECT_EQ(source->height(), 30);
        StereoFrame f;
        for (int k = 1; k <= 3; ++k) {
            ASSERT_TRUE(source->next(f)) << spec;
            EXPECT_EQ(f.left, pattern_image(40, 30, k));
            EXPECT_EQ(f.right, pattern_image(40, 30, k + 10));
            EXPECT_EQ(f.index, k - 1);
        }
        EXPECT_FALSE(source->next(f));  // the sequence ends: a clean stop
    }
    // Looping starts again.
    SourceOptions loop;
    loop.loop = true;
    auto source = open_source("pairs:" + (d / "L").string() + "," + (d / "R").string(), loop);
    StereoFrame f;
    for (int k = 0; k < 4; ++k) ASSERT_TRUE(source->next(f));
    EXPECT_EQ(f.left, pattern_image(40, 30, 1));
    fs::remove_all(d);
}

TEST(ImagePairs, BadInputNamesTheFile) {
    const fs::path d = fresh_dir("bad");
    EXPECT_NE(error_of("pairs:" + (d / "l_%d.png").string() + "," + (d / "r_%d.png").string()).find("l_%d.png"),
              std::string::npos);
    EXPECT_NE(error_of("pairs:" + (d / "nowhere").string() + "," + d.string()).find("nowhere"), std::string::npos);
    // Unequal sizes in one pair.
    write_png((d / "l_0.png").string(), pattern_image(40, 30, 1));
    write_png((d / "r_0.png").string(), pattern_image(42, 30, 1));
    const std::string e = error_of("pairs:" + (d / "l_%d.png").string() + "," + (d / "r_%d.png").string());
    EXPECT_NE(e.find("r_0.png"), std::string::npos) << e;
    EXPECT_NE(e.find("differs"), std::string::npos) << e;
    // Unequal frame counts.
    write_png((d / "r_0.png").string(), pattern_image(40, 30, 1));
    write_png((d / "l_1.png").string(), pattern_image(40, 30, 2));
    EXPECT_NE(error_of("pairs:" + (d / "l_%d.png").string() + "," + (d / "r_%d.png").string()).find("2 frames"),
              std::string::npos);
    // A later frame of another size fails when it is read, naming it.
    write_png((d / "r_1.png").string(), pattern_image(40, 31, 2));
    auto source = open_source("pairs:" + (d / "l_%d.png").string() + "," + (d / "r_%d.png").string(), {});
    StereoFrame f;
    ASSERT_TRUE(source->next(f));
    try {
        source->next(f);
        FAIL() << "no error for a frame of another size";
    } catch (const Error& err) {
        EXPECT_NE(std::string(err.what()).find("r_1.png"), std::string::npos) << err.what();
    }
    fs::remove_all(d);
}

TEST(Sources, BadSpecificationsSayWhatIsExpected) {
    EXPECT_NE(error_of("nonsense").find("expected"), std::string::npos);
    EXPECT_NE(error_of("tv:1").find("unknown kind"), std::string::npos);
    EXPECT_NE(error_of("synthetic:cat").find("person"), std::string::npos);
    EXPECT_NE(error_of("pairs:onlyone").find("pairs:LEFT,RIGHT"), std::string::npos);
    EXPECT_NE(error_of("sbs:/no/such/file.png").find("/no/such/file.png"), std::string::npos);
    // This test program links only the core library: no video or camera without the adapter.
    EXPECT_NE(error_of("camera:0").find("OpenCV"), std::string::npos);
    EXPECT_NE(error_of("sbs:movie.avi").find("OpenCV"), std::string::npos);
}

TEST(Sources, ASpecificationIsTakenApartIntoItsKindFilesAndCameras) {
    const SourceSpec pairs = parse_source_spec("pairs:l/%04d.png,r/a,b.png");
    EXPECT_EQ(pairs.text, "pairs:l/%04d.png,r/a,b.png");
    EXPECT_EQ(pairs.kind, "pairs");
    EXPECT_EQ(pairs.argument, "l/%04d.png,r/a,b.png");
    EXPECT_EQ(pairs.files, (std::vector<std::string>{"l/%04d.png", "r/a,b.png"}));  // split at the first comma
    EXPECT_TRUE(pairs.cameras.empty());
    for (const std::string kind : {"sbs", "interlaced"}) {
        const SourceSpec still = parse_source_spec(kind + ":a:b.avi");  // split at the first colon
        EXPECT_EQ(still.kind, kind);
        EXPECT_EQ(still.files, (std::vector<std::string>{"a:b.avi"}));
    }
    const SourceSpec synthetic = parse_source_spec("synthetic:person");
    EXPECT_EQ(synthetic.kind, "synthetic");
    EXPECT_EQ(synthetic.argument, "person");
    EXPECT_TRUE(synthetic.files.empty());
    EXPECT_EQ(parse_source_spec("camera:2").cameras, (std::vector<int>{2}));
    EXPECT_EQ(parse_source_spec("camera:0,13").cameras, (std::vector<int>{0, 13}));
    EXPECT_TRUE(parse_source_spec("camera:0,13").files.empty());
}

TEST(Sources, ASpecificationOfTheWrongShapeIsRefusedInOneLineNamingTheSource) {
    auto refusal = [](const std::string& text) -> std::string {
        try {
            parse_source_spec(text);
        } catch (const ParameterError& e) {
            EXPECT_EQ(e.parameter(), "source") << text;
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
            EXPECT_EQ(std::string(e.what()).rfind("source: " + text + ": ", 0), 0u) << e.what();
            return e.problem();
        }
        ADD_FAILURE() << text << ": accepted";
        return "";
    };
    EXPECT_NE(refusal("nonsense").find("expected synthetic:person"), std::string::npos);
    EXPECT_NE(refusal("pairs:").find("expected synthetic:person"), std::string::npos);
    EXPECT_NE(refusal("tv:1").find("unknown kind 'tv'"), std::string::npos);
    EXPECT_NE(refusal("synthetic:cat").find("'person'"), std::string::npos);
    for (const char* pairs : {"pairs:onlyone", "pairs:,right", "pairs:left,"})
        EXPECT_NE(refusal(pairs).find("pairs:LEFT,RIGHT"), std::string::npos) << pairs;
    for (const char* camera : {"camera:x", "camera:-1", "camera:1,", "camera:1,2,3", "camera:2.5"})
        EXPECT_NE(refusal(camera).find("camera numbers >= 0"), std::string::npos) << camera;
}

TEST(StillImages, SideBySideAndInterlacedSplitIntoTheTwoViews) {
    const fs::path d = fresh_dir("still");
    const ImageU8 l = pattern_image(30, 20, 1), r = pattern_image(30, 20, 2);
    ImageU8 sbs(60, 20), inter(30, 40);
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 30; ++x) {
            sbs(x, y) = l(x, y);
            sbs(x + 30, y) = r(x, y);
            inter(x, 2 * y) = l(x, y);
            inter(x, 2 * y + 1) = r(x, y);
        }
    write_png((d / "sbs.png").string(), sbs);
    write_png((d / "inter.png").string(), inter);
    for (const std::string& spec : {"sbs:" + (d / "sbs.png").string(), "interlaced:" + (d / "inter.png").string()}) {
        auto source = open_source(spec, {});
        StereoFrame f;
        for (int k = 0; k < 2; ++k) {
            ASSERT_TRUE(source->next(f));
            EXPECT_EQ(f.left, l) << spec;
            EXPECT_EQ(f.right, r) << spec;
        }
    }
    // Odd sizes cannot be split.
    write_png((d / "odd.png").string(), pattern_image(31, 21, 3));
    EXPECT_NE(error_of("sbs:" + (d / "odd.png").string()).find("even width"), std::string::npos);
    EXPECT_NE(error_of("interlaced:" + (d / "odd.png").string()).find("even height"), std::string::npos);
    fs::remove_all(d);
}

TEST(LatestValue, TheReaderGetsTheNewestAndDropsAreCounted) {
    realtime::LatestValue<int> v;
    EXPECT_FALSE(v.refresh());
    v.write_slot() = 1;
    EXPECT_FALSE(v.publish());
    v.write_slot() = 2;
    EXPECT_TRUE(v.publish());  // 1 was never read
    EXPECT_TRUE(v.refresh());
    EXPECT_EQ(v.read_slot(), 2);
    EXPECT_FALSE(v.refresh());
    EXPECT_EQ(v.read_slot(), 2);
    v.write_slot() = 3;
    EXPECT_FALSE(v.publish());
    EXPECT_TRUE(v.refresh());
    EXPECT_EQ(v.read_slot(), 3);
}

TEST(LatestValue, TwoThreadsNeverShareASlotAndEveryValueIsTakenOrCountedDropped) {
    // The writer fills a whole slot with one number; the reader must never see a mix, each value
    // it takes is newer than the last, and every value published is either taken by the reader or
    // reported dropped by publish(), never both: seen + dropped = published. (On x86 a weaker
    // memory order than the buffer's would not show here; the ThreadSanitizer build in CI runs
    // this test and reports the race it would make.)
    struct Block {
        std::int64_t values[64];
    };
    realtime::LatestValue<Block> v;
    constexpr std::int64_t kCount = 200000;
    std::atomic<bool> done{false};
    std::int64_t dropped = 0;
    std::thread writer([&] {
        for (std::int64_t i = 1; i <= kCount; ++i) {
            for (auto& x : v.write_slot().values) x = i;
            dropped += v.publish();
        }
        done = true;
    });
    std::int64_t last = 0, seen = 0;
    bool torn = false, not_newer = false;
    while (!done.load() || v.fresh()) {
        if (!v.refresh()) continue;
        const Block& b = v.read_slot();
        for (auto x : b.values) torn |= x != b.values[0];
        not_newer |= b.values[0] <= last;
        last = b.values[0];
        ++seen;
    }
    writer.join();
    EXPECT_FALSE(torn);
    EXPECT_FALSE(not_newer);
    EXPECT_EQ(last, kCount);
    EXPECT_GT(seen, 0);
    EXPECT_EQ(seen + dropped, kCount) << seen << " seen, " << dropped << " dropped";
}
