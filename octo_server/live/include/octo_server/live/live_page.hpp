#pragma once
// PREFIX.html of a live save: the same self-contained page an offline run writes
// (octo_server/viewer/standalone.hpp), from the snapshot saved, the path mapped so far, the
// save's report and, once the source ended, the scene's truth outline.

#include "octo_server/live/mapper.hpp"
#include "octo_server/live/saver.hpp"
#include "radar_io/core/source.hpp"

namespace omni {

// The page writer for MapSaver::set_page(); mapper and source must outlive the saver.
MapSaver::PageFn live_page_writer(const LiveMapper& mapper, const Source& source);

}  // namespace omni
