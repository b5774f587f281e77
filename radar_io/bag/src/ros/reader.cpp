#include "radar_io/bag/reader.hpp"

#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>

#include <algorithm>
#include <map>
#include <tuple>

#include "codec.hpp"
#include "scan.hpp"

namespace omni {

namespace {

using Wanted = std::map<std::string, BagTopicKind>;

Wanted wanted_topics(const BagOptions& o) {
  Wanted w;
  const std::pair<const std::string*, BagTopicKind> all[] = {{&o.radar_topic, BagTopicKind::Radar},
                                                             {&o.odom_topic, BagTopicKind::Odometry},
                                                             {&o.tf_topic, BagTopicKind::Tf},
                                                             {&o.map_topic, BagTopicKind::Map}};
  for (const auto& [topic, kind] : all)
    if (!topic->empty()) w.emplace(*topic, kind);
  return w;
}

bool expected_type(BagTopicKind kind, const std::string& datatype, const std::string& md5sum) {
  const RosMessageType& t = ros_message_type(kind);
  return datatype == t.datatype && md5sum == t.md5sum;
}

// Adds one message of (topic, type, md5) to a topic list kept sorted by those three.
void count_topic(std::vector<BagTopicInfo>& topics, const std::string& topic, const std::string& datatype,
                 const std::string& md5sum, long messages) {
  const auto key = std::tie(topic, datatype, md5sum);
  auto it = std::lower_bound(topics.begin(), topics.end(), key, [](const BagTopicInfo& t, const auto& k) {
    return std::tie(t.topic, t.datatype, t.md5sum) < k;
  });
  if (it == topics.end() || std::tie(it->topic, it->datatype, it->md5sum) != key)
    it = topics.insert(it, BagTopicInfo{topic, datatype, md5sum, 0});
  it->messages += messages;
}

}  // namespace

// One serialized message of a wanted topic, before its type check and decoding.
struct RawMessage {
  BagTopicKind kind = BagTopicKind::Radar;
  bool type_ok = false;
  double record_time_s = 0.0;
  const std::uint8_t* data = nullptr;
  std::uint32_t size = 0;
};

class BagReader::Impl {
 public:
  virtual ~Impl() = default;
  // The next message of a wanted topic; false at the end. May throw rosbag::BagException.
  virtual bool next(RawMessage& out) = 0;
  virtual double progress() const = 0;
  rosbag_codec::Decoder decoder;
};

namespace {

// Through the index at the end of the bag: rosbag::View merges the wanted topics by time.
class IndexedImpl : public BagReader::Impl {
 public:
  IndexedImpl(const std::string& path, const Wanted& wanted, std::vector<BagTopicInfo>& topics) : wanted_(wanted) {
    bag_.open(path, rosbag::bagmode::Read);
    rosbag::View all(bag_);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      rosbag::View one(bag_, [id = c->id](const rosbag::ConnectionInfo* x) { return x->id == id; });
      count_topic(topics, c->topic, c->datatype, c->md5sum, static_cast<long>(one.size()));
    }
    std::vector<std::string> names;
    for (const auto& [topic, kind] : wanted) names.push_back(topic);
    view_ = std::make_unique<rosbag::View>(bag_, rosbag::TopicQuery(names));
    it_ = view_->begin();
    total_ = view_->size();
  }

  bool next(RawMessage& out) override {
    if (it_ == view_->end()) return false;
    const rosbag::MessageInstance& m = *it_;
    out.kind = wanted_.at(m.getTopic());
    out.type_ok = expected_type(out.kind, m.getDataType(), m.getMD5Sum());
    out.record_time_s = m.getTime().toSec();
    out.size = out.type_ok ? m.size() : 0;
    // A compressed chunk's records are not walked beforehand (index_record_problem): a message
    // longer than any chunk is a corrupt length, not one to allocate.
    if (out.size > kMaxChunkBytes)
      throw rosbag::BagFormatException("a message on " + m.getTopic() + " claims " + std::to_string(out.size) +
                                       " bytes, more than any chunk holds");
    buffer_.resize(out.size);
    if (out.type_ok) {
      ros::serialization::OStream stream(buffer_.data(), out.size);
      m.write(stream);
    }
    out.data = buffer_.data();
    ++it_;
    ++done_;
    return true;
  }

  double progress() const override {
    return total_ == 0 ? 1.0 : static_cast<double>(done_) / static_cast<double>(total_);
  }

 private:
  Wanted wanted_;
  rosbag::Bag bag_;
  std::unique_ptr<rosbag::View> view_;
  rosbag::View::iterator it_;
  std::uint32_t total_ = 0, done_ = 0;
  std::vector<std::uint8_t> buffer_;
};

// Record by record from the start (no usable index).
class ScanImpl : public BagReader::Impl {
 public:
  ScanImpl(const std::string& path, const Wanted& wanted, std::vector<BagTopicInfo>& topics)
      : wanted_(wanted), scanner_(path) {
    BagScanner census(path);  // a first pass over the records lists the topics
    std::map<std::uint32_t, long> counts;
    BagScanner::Message m;
    while (census.next(m)) ++counts[m.conn];
    for (const auto& [id, c] : census.connections()) count_topic(topics, c.topic, c.datatype, c.md5sum, counts[id]);
  }

  bool next(RawMessage& out) override {
    BagScanner::Message m;
    while (scanner_.next(m)) {
      const BagScanner::Connection* c = scanner_.connection(m.conn);
      if (!c) continue;  // a message before its connection record: not a valid bag record
      const auto w = wanted_.find(c->topic);
      if (w == wanted_.end()) continue;
      out = {w->second, expected_type(w->second, c->datatype, c->md5sum), m.time_s, m.data, m.size};
      return true;
    }
    return false;
  }

  double progress() const override {
    return scanner_.file_size() == 0
               ? 1.0
               : static_cast<double>(scanner_.offset()) / static_cast<double>(scanner_.file_size());
  }
  const std::string& stop_reason() const { return scanner_.stop_reason(); }

 private:
  Wanted wanted_;
  BagScanner scanner_;
};

}  // namespace

BagReader::BagReader(const std::string& path, const BagOptions& options) : path_(path) {
  const Wanted wanted = wanted_topics(options);
  // Records rosbag_storage would read without checking their lengths send the bag to the scanner.
  const std::string damaged = index_record_problem(path);
  try {
    if (!damaged.empty()) throw rosbag::BagFormatException(damaged);
    impl_ = std::make_unique<IndexedImpl>(path, wanted, topics_);
  } catch (const rosbag::BagException& e) {
    topics_.clear();
    status_.indexed = false;
    status_.index_problem = dynamic_cast<const rosbag::BagUnindexedException*>(&e)
                                ? "the bag has no index (the recorder was stopped before closing it)"
                                : std::string("the index cannot be read (") + e.what() + "); the file may be cut short";
    impl_ = std::make_unique<ScanImpl>(path, wanted, topics_);  // throws BagError for a non-bag
  }
}

BagReader::~BagReader() = default;

bool BagReader::next(BagMessage& out) {
  RawMessage raw;
  while (true) {
    try {
      if (!impl_->next(raw)) break;
    } catch (const rosbag::BagException& e) {
      status_.stopped_early = true;
      status_.stop_reason = "after message " + std::to_string(status_.messages) + ": " + e.what();
      return false;
    }
    if (!raw.type_ok) {
      ++status_.wrong_type;
      continue;
    }
    if (!impl_->decoder.decode(raw.kind, raw.data, raw.size, out)) {
      ++status_.undecodable;
      continue;
    }
    out.record_time_s = raw.record_time_s;
    ++status_.messages;
    return true;
  }
  if (const auto* scan = dynamic_cast<const ScanImpl*>(impl_.get()); scan && !scan->stop_reason().empty()) {
    status_.stopped_early = true;
    status_.stop_reason = scan->stop_reason();
  }
  return false;
}

double BagReader::progress() const {
  return impl_->progress();
}

}  // namespace omni
