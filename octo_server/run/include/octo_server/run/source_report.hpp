#pragma once
// What a source says about its own reading (counters, warnings) in the run report.

#include <nlohmann/json.hpp>

#include "radar_io/core/source.hpp"

namespace omni {

// Sets report["source_counts"] to the source's counters (an object of numbers) and
// report["warnings"] to its warnings (a list of sentences, possibly empty).
void add_source_report(const Source& source, nlohmann::json& report);

}  // namespace omni
