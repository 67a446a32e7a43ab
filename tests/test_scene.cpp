// Scene folders: reading scene.json and the bundled scenes, listing, and every kind of bad folder.
#include "videt/eval/scene.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <string>
#include <vector>

#include "scratch_dir.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kStereoDir = fs::path(VIDET_DATA_DIR) / "stereo";

void write_text(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

// A minimal valid scene folder: 8x4 views and GT.
fs::path make_scene(const fs::path& root, const std::string& name, const std::string& json) {
    const fs::path folder = root / name;
    fs::create_directories(folder);
    videt::write_png((folder / "left.png").string(), videt::ImageU8(8, 4, 3, 100));
    videt::write_png((folder / "right.png").string(), videt::ImageU8(8, 4, 3, 100));
    videt::write_png((folder / "gt.png").string(), videt::ImageU8(8, 4, 1, 12));
    write_text(folder / "scene.json", json);
    return folder;
}

template <typename Fn>
void expect_throws_naming(Fn&& fn, const std::string& name, const std::string& problem = "") {
    try {
        fn();
        ADD_FAILURE() << "expected videt::Error naming " << name;
    } catch (const videt::Error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(name), std::string::npos) << message;
        EXPECT_NE(message.find(problem), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    }
}

TEST(Scene, ListsTheBundledScenesSortedByFolder) {
    const auto scenes = videt::eval::list_scenes(kStereoDir);
    std::vector<std::string> folders;
    for (const auto& s : scenes) folders.push_back(s.folder.filename().string());
    const std::vector<std::string> expected{"aloe",  "art",      "baby1", "books", "bowling1", "cloth1", "cones",
                                            "dolls", "rocks1", "sawtooth", "teddy", "tsukuba", "venus"};
    EXPECT_EQ(folders, expected);
    for (const auto& s : scenes) {
        // scene.json spells some names capitalised ("Aloe"); the folder is lower case.
        std::string lower = s.name;
        for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        EXPECT_EQ(lower, s.folder.filename().string());
        EXPECT_EQ(s.left, s.folder / "left.png");
        EXPECT_EQ(s.right, s.folder / "right.png");
        EXPECT_EQ(s.ground_truth, s.folder / "gt.png");
    }
}

TEST(Scene, ReadsMetadataAndMasks) {
    const auto tsukuba = videt::eval::read_scene(kStereoDir / "tsukuba");
    EXPECT_EQ(tsukuba.name, "tsukuba");
    EXPECT_EQ(tsukuba.gt_scale, 16.0);
    EXPECT_EQ(tsukuba.max_disparity, 14);
    EXPECT_EQ(tsukuba.masks, (std::vector<std::string>{"all", "nonocc", "disc"}));

    const auto art = videt::eval::read_scene(kStereoDir / "art");
    EXPECT_EQ(art.gt_scale, 3.0);
    EXPECT_EQ(art.max_disparity, 75);
    EXPECT_TRUE(art.masks.empty());

    const auto venus = videt::eval::read_scene(kStereoDir / "venus");
    EXPECT_EQ(venus.gt_scale, 8.0);
    EXPECT_EQ(venus.max_disparity, 20);
}

TEST(Scene, RejectsBadSceneFolders) {
    ScratchDir dir;
    const std::string good = R"({"name": "s", "gt_scale": 4, "max_disparity": 10})";
    const fs::path ok = make_scene(dir.path(), "ok", good);
    EXPECT_EQ(videt::eval::read_scene(ok).max_disparity, 10);

    const fs::path empty = dir.path() / "empty";
    fs::create_directories(empty);
    expect_throws_naming([&] { videt::eval::read_scene(empty); }, (empty / "scene.json").string(), "cannot open");

    const auto json_case = [&](const std::string& folder, const std::string& json, const std::string& problem) {
        const fs::path f = make_scene(dir.path(), folder, json);
        expect_throws_naming([&] { videt::eval::read_scene(f); }, (f / "scene.json").string(), problem);
    };
    json_case("truncated", R"({"name": "s", "gt_scale": )", "gt_scale: not valid JSON");
    json_case("array", R"([1, 2])", "JSON object");
    json_case("no_scale", R"({"name": "s", "max_disparity": 10})", "gt_scale");
    json_case("zero_scale", R"({"name": "s", "gt_scale": 0, "max_disparity": 10})", "gt_scale");
    json_case("text_scale", R"({"name": "s", "gt_scale": "4", "max_disparity": 10})", "gt_scale");
    json_case("no_max", R"({"name": "s", "gt_scale": 4})", "max_disparity");
    json_case("negative_max", R"({"name": "s", "gt_scale": 4, "max_disparity": -1})", "max_disparity");
    json_case("fraction_max", R"({"name": "s", "gt_scale": 4, "max_disparity": 10.5})", "max_disparity");
    json_case("huge_max", R"({"name": "s", "gt_scale": 4, "max_disparity": 99999})", "max_disparity");  // > 4000
    json_case("overflow_scale", R"({"name": "s", "gt_scale": 1e999, "max_disparity": 10})", "gt_scale");
    json_case("no_name", R"({"gt_scale": 4, "max_disparity": 10})", "name");
    json_case("empty_name", R"({"name": "", "gt_scale": 4, "max_disparity": 10})", "name");

    const fs::path no_gt = make_scene(dir.path(), "no_gt", good);
    fs::remove(no_gt / "gt.png");
    expect_throws_naming([&] { videt::eval::read_scene(no_gt); }, (no_gt / "gt.png").string(), "missing");
    const fs::path no_right = make_scene(dir.path(), "no_right", good);
    fs::remove(no_right / "right.png");
    expect_throws_naming([&] { videt::eval::read_scene(no_right); }, (no_right / "right.png").string(), "missing");
}

TEST(Scene, ListingChecksTheRootAndSorts) {
    ScratchDir dir;
    expect_throws_naming([&] { videt::eval::list_scenes(dir.path() / "nowhere"); }, "nowhere", "not a folder");
    expect_throws_naming([&] { videt::eval::list_scenes(dir.path()); }, dir.path().string(), "no scene");
    make_scene(dir.path(), "b", R"({"name": "bee", "gt_scale": 2, "max_disparity": 3})");
    make_scene(dir.path(), "a", R"({"name": "ay", "gt_scale": 2, "max_disparity": 3})");
    fs::create_directories(dir.path() / "c_not_a_scene");
    write_text(dir.path() / "stray.txt", "x");
    const auto scenes = videt::eval::list_scenes(dir.path());
    ASSERT_EQ(scenes.size(), 2u);
    EXPECT_EQ(scenes[0].name, "ay");
    EXPECT_EQ(scenes[1].name, "bee");
    // One bad scene among good ones: the error names it.
    make_scene(dir.path(), "d", R"({"name": "dee", "gt_scale": -2, "max_disparity": 3})");
    expect_throws_naming([&] { videt::eval::list_scenes(dir.path()); }, (dir.path() / "d" / "scene.json").string());
}

}  // namespace
