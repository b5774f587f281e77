#include "octo_server/run/recording.hpp"

#include "octo_server/run/source_factory.hpp"

namespace omni {

std::unique_ptr<BagWriter> start_recording(const std::string& path, const AppConfig& config, Source& source) {
  if (!source.attach_recorder(nullptr)) {  // asks whether it can, before any file is created
    std::string hint;
    if (config.source_uri.starts_with("sim:") && config.sim.level == SimLevel::Profile)
      hint = ": sim.level=profile renders range profiles, not packed echoes; add --set sim.level=raw";
    throw SourceError("--record " + path + ": the source " + source.describe() +
                      " has no raw radar messages to record" + hint);
  }
  auto writer = std::make_unique<BagWriter>(path, config.bag);
  source.attach_recorder(writer.get());
  return writer;
}

}  // namespace omni
