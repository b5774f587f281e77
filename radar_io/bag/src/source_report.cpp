// BagSource's counters and warnings for the run report (radar_io/bag/source.hpp).

#include <cstdio>

#include "radar_io/bag/source.hpp"

namespace omni {

namespace {

std::string count_text(long n, const char* what) {
  return std::to_string(n) + " " + what;
}

}  // namespace

std::vector<std::pair<std::string, double>> BagSource::counters() const {
  const BagReadStatus& read = reader_.status();
  const EchoCounts& echo = processor_.decoder().counts();
  const PoseFilterCounts& odom = odom_filter_.counts();
  const PoseFilterCounts& tf = tf_filter_.counts();
  auto d = [](long v) { return static_cast<double>(v); };
  std::vector<std::pair<std::string, double>> c = {
      {"indexed", read.indexed ? 1.0 : 0.0},
      {"stopped_early", read.stopped_early ? 1.0 : 0.0},
      {"messages_read", d(read.messages)},
      {"messages_wrong_type", d(read.wrong_type)},
      {"messages_undecodable", d(read.undecodable)},
      {"radar_messages", d(stats_.radar_messages)},
      {"radar_accepted", d(echo.accepted)},
      {"radar_rejected", d(echo.rejected_total())},
      {"sweeps", d(stats_.sweeps)},
      {"sweeps_mapped", d(stats_.sweeps_mapped)},
      {"sweeps_before_first_pose", d(stats_.sweeps_before_first_pose)},
      {"sweeps_after_last_pose", d(stats_.sweeps_after_last_pose)},
      {"sweeps_out_of_order", d(stats_.sweeps_out_of_order)},
      {"odometry_messages", d(stats_.odometry_messages)},
      {"odometry_accepted", d(odom.accepted)},
      {"odometry_repeats", d(odom.repeats)},
      {"odometry_invalid", d(odom.invalid)},
      {"odometry_not_increasing", d(odom.not_increasing)},
      {"odometry_other_frame", d(stats_.odometry_other_frame)},
      {"tf_messages", d(stats_.tf_messages)},
      {"tf_without_map_odom", d(stats_.tf_without_map_odom)},
      {"map_odom_accepted", d(tf.accepted)},
      {"map_odom_repeats", d(tf.repeats)},
      {"map_odom_invalid", d(tf.invalid)},
      {"map_odom_not_increasing", d(tf.not_increasing)},
      {"map_messages", d(stats_.map_messages)},
      {"maps_invalid", d(stats_.maps_invalid)},
      {"radar_mileage_m", stats_.radar_mileage_m},
  };
  for (std::size_t i = 0; i < kEchoRejectKinds; ++i)
    c.emplace_back(std::string("radar_rejected_") + echo_reject_name(static_cast<EchoReject>(i)), d(echo.rejected[i]));
  return c;
}

std::vector<std::string> BagSource::warnings() const {
  const BagReadStatus& read = reader_.status();
  const PoseFilterCounts& odom = odom_filter_.counts();
  const PoseFilterCounts& tf = tf_filter_.counts();
  const EchoCounts& echo = processor_.decoder().counts();
  std::vector<std::string> w;
  const std::string file = reader_.path() + ": ";
  if (!read.indexed) w.push_back(file + read.index_problem + "; read record by record");
  if (read.stopped_early)
    w.push_back(file + "reading stopped early at " + read.stop_reason + "; mapped what was readable");
  if (read.wrong_type > 0)
    w.push_back(file + count_text(read.wrong_type, "messages") + " on bag topics with another type or MD5 skipped " +
                "(expected " + ros_message_type(BagTopicKind::Radar).datatype + " [" +
                ros_message_type(BagTopicKind::Radar).md5sum + "] on " + options_.radar_topic + ")");
  if (read.undecodable > 0)
    w.push_back(file + count_text(read.undecodable, "messages") + " do not deserialize: skipped");
  if (echo.rejected_total() > 0)
    w.push_back(file + count_text(echo.rejected_total(), "radar messages") +
                " rejected by the decoder (last: " + last_echo_rejection_ + ")");
  if (odom.invalid > 0)
    w.push_back(file + count_text(odom.invalid, "odometry messages") + " with NaN/inf or a broken quaternion skipped");
  if (odom.not_increasing > 0)
    w.push_back(file + count_text(odom.not_increasing, "odometry messages") +
                " stamped at or before the previous one skipped");
  if (stats_.odometry_other_frame > 0)
    w.push_back(file + count_text(stats_.odometry_other_frame, "odometry messages") + " in frame '" + odom_frame_seen_ +
                "', not bag.odom_frame '" + options_.odom_frame + "' (used as odom)");
  if (tf.invalid + tf.not_increasing > 0)
    w.push_back(file + count_text(tf.invalid + tf.not_increasing, "map -> odom transforms") +
                " broken or out of order skipped");
  if (stats_.tf_without_map_odom > 0)
    w.push_back(file + count_text(stats_.tf_without_map_odom, "/tf messages") + " without " + options_.map_frame +
                " -> " + options_.odom_frame + " skipped");
  if (bag_has_tf_ && tf.accepted == 0 && finished_)
    w.push_back(file + "no " + options_.map_frame + " -> " + options_.odom_frame + " correction in " +
                options_.tf_topic + ": odometry used uncorrected");
  const long unposed = stats_.sweeps_before_first_pose + stats_.sweeps_after_last_pose;
  if (unposed > 0)
    w.push_back(file + count_text(unposed, "sweeps") + " outside the odometry's time span skipped (" +
                std::to_string(stats_.sweeps_before_first_pose) + " before the first pose, " +
                std::to_string(stats_.sweeps_after_last_pose) + " after the last)");
  if (stats_.sweeps_out_of_order > 0)
    w.push_back(file + count_text(stats_.sweeps_out_of_order, "sweeps") +
                " stamped before sweeps already mapped skipped");
  if (stats_.maps_invalid > 0)
    w.push_back(file + count_text(stats_.maps_invalid, "/map messages") + " malformed: ignored");
  return w;
}

}  // namespace omni
