#include "videt/eval/scene.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/json_file.hpp"
#include "videt/error.hpp"

namespace videt::eval {
namespace fs = std::filesystem;

namespace {

constexpr std::int64_t kMaxSceneFileBytes = std::int64_t{1} << 20;  // 1 MiB: data/stereo's are about 4 KB
constexpr long long kMaxSceneDisparity = 4000;                        // as StereoParams::validate

const nlohmann::json& required_field(const nlohmann::json& doc, const char* key, const fs::path& file) {
    const auto it = doc.find(key);
    if (it == doc.end()) throw Error(file.string() + ": missing field \"" + key + "\"");
    return *it;
}

[[noreturn]] void invalid_field(const char* key, const fs::path& file, const std::string& expected) {
    throw Error(file.string() + ": field \"" + key + "\" must be " + expected);
}

fs::path existing_file(const fs::path& folder, const char* name) {
    fs::path path = folder / name;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw Error(path.string() + ": missing scene file");
    return path;
}

}  // namespace

Scene read_scene(const fs::path& folder) {
    const fs::path json_path = folder / "scene.json";
    const nlohmann::json doc = detail::read_json_file(json_path.string(), kMaxSceneFileBytes, "scene.json",
                                                      /*allow_comments=*/false);
    if (!doc.is_object()) throw Error(json_path.string() + ": expected a JSON object");

    Scene scene;
    scene.folder = folder;
    const nlohmann::json& name = required_field(doc, "name", json_path);
    if (!name.is_string() || name.get<std::string>().empty() || name.get<std::string>().size() > 200 ||
        detail::printable_key(name.get<std::string>()) != name.get<std::string>())
        invalid_field("name", json_path, "a non-empty string of at most 200 printable characters");
    scene.name = name.get<std::string>();

    const nlohmann::json& gt_scale = required_field(doc, "gt_scale", json_path);
    if (!gt_scale.is_number() || !(gt_scale.get<double>() > 0) || !std::isfinite(gt_scale.get<double>()))
        invalid_field("gt_scale", json_path, "a number > 0");
    scene.gt_scale = gt_scale.get<double>();

    const nlohmann::json& max_disparity = required_field(doc, "max_disparity", json_path);
    if (!max_disparity.is_number_integer() || max_disparity.get<long long>() < 0 ||
        max_disparity.get<long long>() > kMaxSceneDisparity)
        invalid_field("max_disparity", json_path, "an integer from 0 to " + std::to_string(kMaxSceneDisparity));
    scene.max_disparity = max_disparity.get<int>();

    scene.left = existing_file(folder, "left.png");
    scene.right = existing_file(folder, "right.png");
    scene.ground_truth = existing_file(folder, "gt.png");
    std::error_code ec;
    for (const char* mask : {"all", "nonocc", "disc"})
        if (fs::is_regular_file(folder / (std::string(mask) + ".png"), ec)) scene.masks.emplace_back(mask);
    return scene;
}

std::vector<Scene> list_scenes(const fs::path& root) {
    std::error_code ec;
    if (!fs::is_directory(root, ec)) throw Error(root.string() + ": not a folder");
    std::vector<fs::path> folders;
    for (fs::directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
        std::error_code entry_ec;
        if (it->is_directory(entry_ec) && fs::is_regular_file(it->path() / "scene.json", entry_ec))
            folders.push_back(it->path());
    }
    if (ec) throw Error(root.string() + ": cannot list: " + ec.message());
    if (folders.empty()) throw Error(root.string() + ": no scene folders (none holds a scene.json)");
    std::sort(folders.begin(), folders.end(),
              [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
    std::vector<Scene> scenes;
    scenes.reserve(folders.size());
    for (const fs::path& folder : folders) scenes.push_back(read_scene(folder));
    return scenes;
}

GroundTruth load_ground_truth(const Scene& scene) {
    const bool has_masks = !scene.masks.empty();
    return load_ground_truth(scene.ground_truth.string(), scene.gt_scale, has_masks ? scene.folder.string() : "");
}

}  // namespace videt::eval
