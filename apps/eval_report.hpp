#pragma once
// Printing evaluation results (videt/eval) as text tables and JSON, shared by `videt eval` and
// `videt-baseline`. Percentages are 0..100, errors in px, times in ms; NaN prints as "-" in
// tables and null in JSON.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "videt/eval/benchmark.hpp"
#include "videt/eval/middlebury.hpp"

namespace videt::cli {

// Rows: one per region. Columns: bad > 0.5/1/2/4 px %, density %, MAE, RMS, scored pixels.
std::string metrics_table(const std::vector<eval::RegionMetrics>& regions);

// One scene: a row per region of the dense map (holes = bad) and, where present, of the
// semi-dense map (bad % over its valid pixels only), and the time per pair.
std::string scene_table(const eval::SceneEvaluation& scene);

// The mean over scenes, laid out like scene_table.
std::string mean_table(const eval::BenchmarkResult& result);

nlohmann::json metrics_json(const eval::RegionMetrics& metrics);
nlohmann::json regions_json(const std::vector<eval::RegionMetrics>& regions);  // keyed by region name

// {"method", "settings", "scenes": [{"scene", "time_ms", "dense": {region: ...}, "semi_dense"}],
//  "mean": {"time_ms", "dense": {region: {..., "scene_count"}}, "semi_dense"}}
nlohmann::json benchmark_json(const std::string& method, const nlohmann::json& settings,
                              const eval::BenchmarkResult& result);

}  // namespace videt::cli
