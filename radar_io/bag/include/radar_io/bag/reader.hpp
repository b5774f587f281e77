#pragma once
// Streaming reader of ROS 1 bags in the thesis layout (docs/data-formats.md#bag-layout), on
// Debian's rosbag_storage: one message at a time, so memory does not grow with the bag.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "radar_io/bag/options.hpp"
#include "radar_io/bag/records.hpp"

namespace omni {

// How reading went: which path was taken, where it stopped and what it skipped.
struct BagReadStatus {
  bool indexed = true;         // through the bag's index (rosbag::View); false: record by record
  std::string index_problem;   // why the index was not used ("" when it was)
  bool stopped_early = false;  // readable data ended before the file's content did
  std::string stop_reason;     // e.g. "byte 81234 of 90000: file ends inside a message record"
  long messages = 0;           // messages delivered by next()
  long wrong_type = 0;         // messages on a wanted topic with another type or MD5: skipped
  long undecodable = 0;        // messages whose bytes are not a whole message of their type
};

class BagReader {
 public:
  // Opens `path` to read the topics named in `options` (radar, odom, tf, map; an empty name is
  // not read). Uses the bag's index when it is intact; otherwise (a recorder killed before it
  // wrote the index, a file cut short) scans the records from the start and says why in
  // status().index_problem. Throws BagError when the file is not a readable ROS bag v2.0.
  BagReader(const std::string& path, const BagOptions& options);
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  // Every topic of the bag with its type, MD5 and message count, sorted by name.
  const std::vector<BagTopicInfo>& topics() const { return topics_; }

  // The next message of a wanted topic whose connection has that topic's expected type and
  // MD5 (ros_message_type), in bag-time order (file order when scanning). Other messages of
  // wanted topics are counted in status() and skipped. False at the end of the readable data
  // (status().stopped_early tells whether that was the end of the file).
  bool next(BagMessage& out);

  // Fraction of the bag consumed so far, in [0, 1].
  double progress() const;

  const BagReadStatus& status() const { return status_; }
  const std::string& path() const { return path_; }

  class Impl;  // the indexed or the scanning reader (radar_io/src/ros/)

 private:
  std::string path_;
  std::vector<BagTopicInfo> topics_;
  BagReadStatus status_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omni
