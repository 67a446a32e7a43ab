#pragma once
// Scene: one Middlebury scene folder (data/stereo/<scene>/, layout in the README there): the
// rectified views, the left ground truth, the evaluation masks present, and scene.json metadata.
#include <filesystem>
#include <string>
#include <vector>

#include "videt/eval/middlebury.hpp"

namespace videt::eval {

struct Scene {
    std::string name;                     // scene.json "name"
    std::filesystem::path folder;
    double gt_scale = 0;                  // gt.png value per pixel of disparity (> 0)
    int max_disparity = 0;                // px, inclusive: a search over 0..max_disparity covers the GT
    std::filesystem::path left;           // left.png: reference view
    std::filesystem::path right;          // right.png
    std::filesystem::path ground_truth;   // gt.png: left-referenced GT, value / gt_scale px, 0 = unknown
    std::vector<std::string> masks;       // masks present in the folder, of all/nonocc/disc in that order
};

// Reads folder/scene.json and checks that left.png, right.png and gt.png exist. Throws
// videt::Error naming the file on a missing file, invalid JSON or a missing or invalid field
// (name: non-empty printable string, at most 200 characters; gt_scale: number > 0; max_disparity:
// integer from 0 to 4000, the matcher's limit). scene.json must be a regular file of at most 1 MiB.
Scene read_scene(const std::filesystem::path& folder);

// Every sub-folder of root that holds a scene.json, read with read_scene, sorted by folder name.
// Throws videt::Error when root is not a folder or holds no scene.
std::vector<Scene> list_scenes(const std::filesystem::path& root);

// The scene's ground truth with its masks, ready for evaluate_disparity.
GroundTruth load_ground_truth(const Scene& scene);

}  // namespace videt::eval
