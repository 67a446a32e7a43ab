#include "eval_report.hpp"

#include <fmt/format.h>

#include <cmath>

namespace videt::cli {
namespace {

std::string number(double value, int decimals, int width) {
    if (std::isnan(value)) return fmt::format("{:>{}}", "-", width);
    return fmt::format("{:>{}.{}f}", value, width, decimals);
}

std::string header_line(const char* first_column) {
    return fmt::format("  {:<22} {:>8} {:>8} {:>8} {:>8} {:>9} {:>8} {:>8} {:>9}\n", first_column, "bad>0.5", "bad>1",
                       "bad>2", "bad>4", "density", "MAE px", "RMS px", "pixels");
}

// `bad` picks holes-count-as-bad (dense) or over-valid-pixels (semi-dense).
std::string metrics_row(const std::string& label, const eval::RegionMetrics& m, bool over_valid) {
    const auto& bad = over_valid ? m.bad_valid_percent : m.bad_percent;
    return fmt::format("  {:<22} {} {} {} {} {} {} {} {:>9}\n", label, number(bad[0], 2, 8), number(bad[1], 2, 8),
                       number(bad[2], 2, 8), number(bad[3], 2, 8), number(m.density_percent, 2, 9),
                       number(m.mean_abs_error_px, 3, 8), number(m.rms_error_px, 3, 8), m.scored_pixels);
}

constexpr const char* kSemiDenseNote = "  (semi-dense rows: bad % over the map's valid pixels only)\n";

}  // namespace

std::string metrics_table(const std::vector<eval::RegionMetrics>& regions) {
    std::string out = header_line("region (bad %)");
    for (const auto& m : regions) out += metrics_row(m.region, m, false);
    return out;
}

std::string scene_table(const eval::SceneEvaluation& scene) {
    std::string out = fmt::format("{}: {:.2f} ms per pair\n", scene.scene, scene.time_ms);
    out += header_line("map / region");
    for (const auto& m : scene.dense) out += metrics_row("dense " + m.region, m, false);
    for (const auto& m : scene.semi_dense) out += metrics_row("semi-dense " + m.region, m, true);
    if (!scene.semi_dense.empty()) out += kSemiDenseNote;
    return out;
}

std::string mean_table(const eval::BenchmarkResult& result) {
    std::string out = fmt::format("mean over {} scene(s): {:.2f} ms per pair\n", result.scenes.size(), result.mean_time_ms);
    out += header_line("map / region");
    const auto label = [](const char* map, const eval::MeanMetrics& m) {
        return fmt::format("{} {} ({})", map, m.mean.region, m.scene_count);
    };
    for (const auto& m : result.mean_dense) out += metrics_row(label("dense", m), m.mean, false);
    for (const auto& m : result.mean_semi_dense) out += metrics_row(label("semi-dense", m), m.mean, true);
    out += "  (n) = scenes with that region; pixels = summed over them\n";
    if (!result.mean_semi_dense.empty()) out += kSemiDenseNote;
    return out;
}

nlohmann::json metrics_json(const eval::RegionMetrics& m) {
    const auto value = [](double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); };
    nlohmann::json bad = nlohmann::json::object(), bad_valid = nlohmann::json::object();
    for (std::size_t t = 0; t < eval::kBadThresholdsPx.size(); ++t) {
        const std::string key = fmt::format("{}", eval::kBadThresholdsPx[t]);
        bad[key] = value(m.bad_percent[t]);
        bad_valid[key] = value(m.bad_valid_percent[t]);
    }
    return {{"scored_pixels", m.scored_pixels},
            {"valid_pixels", m.valid_pixels},
            {"bad_percent", bad},
            {"bad_valid_percent", bad_valid},
            {"density_percent", value(m.density_percent)},
            {"mae_px", value(m.mean_abs_error_px)},
            {"rms_px", value(m.rms_error_px)}};
}

nlohmann::json regions_json(const std::vector<eval::RegionMetrics>& regions) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& m : regions) out[m.region] = metrics_json(m);
    return out;
}

nlohmann::json benchmark_json(const std::string& method, const nlohmann::json& settings,
                              const eval::BenchmarkResult& result) {
    nlohmann::json scenes = nlohmann::json::array();
    for (const auto& s : result.scenes) {
        nlohmann::json scene{{"scene", s.scene}, {"time_ms", s.time_ms}, {"dense", regions_json(s.dense)}};
        if (!s.semi_dense.empty()) scene["semi_dense"] = regions_json(s.semi_dense);
        scenes.push_back(std::move(scene));
    }
    const auto means_json = [](const std::vector<eval::MeanMetrics>& means) {
        nlohmann::json out = nlohmann::json::object();
        for (const auto& m : means) {
            out[m.mean.region] = metrics_json(m.mean);
            out[m.mean.region]["scene_count"] = m.scene_count;
        }
        return out;
    };
    nlohmann::json mean{{"time_ms", result.mean_time_ms}, {"dense", means_json(result.mean_dense)}};
    if (!result.mean_semi_dense.empty()) mean["semi_dense"] = means_json(result.mean_semi_dense);
    return {{"method", method}, {"settings", settings}, {"scenes", scenes}, {"mean", mean}};
}

}  // namespace videt::cli
