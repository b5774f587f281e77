#pragma once
// The PREFIX_report.json content of one run: counts, timings, memory and, when the source knows
// the truth, the quality figures.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "octo_server/config/app_config.hpp"
#include "octo_server/eval/quality.hpp"
#include "octo_server/pipeline/pipeline.hpp"

namespace omni {

struct RunTiming {
  double data_s = 0.0;        // seconds of data the source covered
  double processing_s = 0.0;  // wall-clock seconds spent reading and mapping
};

// Peak resident set size of this process in MiB (getrusage), 0 when unknown.
double peak_rss_mib();

nlohmann::json make_report(const std::string& source, const std::string& config_file, const AppConfig& config,
                           const PipelineStats& stats, const RadarMap& map, const RunTiming& timing,
                           const std::optional<Quality>& quality);

}  // namespace omni
