#include "octo_server/live/live_page.hpp"

#include <filesystem>

#include "octo_server/viewer/standalone.hpp"

namespace omni {

MapSaver::PageFn live_page_writer(const LiveMapper& mapper, const Source& source) {
  return [&mapper, &source](const RadarMap& snapshot, const SliceGrid& slice, const nlohmann::json& report,
                            const std::string& html_path) {
    const PosePath path = mapper.path();
    StandaloneView view;
    view.title = std::filesystem::path(html_path).stem().string();
    view.map = &snapshot;
    view.slice = &slice;
    view.path = &path;
    // The truth is complete (and no longer written) once the source thread saw the end.
    if (mapper.status().source_state == SourceState::Ended) view.truth = source.truth();
    view.summary = standalone_summary(report);
    write_standalone_html(view, html_path);
  };
}

}  // namespace omni
