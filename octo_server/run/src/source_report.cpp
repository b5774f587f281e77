#include "octo_server/run/source_report.hpp"

namespace omni {

void add_source_report(const Source& source, nlohmann::json& report) {
  nlohmann::json counts = nlohmann::json::object();
  for (const auto& [name, value] : source.counters()) counts[name] = value;
  report["source_counts"] = counts;
  report["warnings"] = source.warnings();
}

}  // namespace omni
