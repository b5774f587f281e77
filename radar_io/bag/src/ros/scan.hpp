#pragma once
// Reads a ROS bag v2.0 record by record from its start, without the index at its end: for bags
// whose index is missing (a recorder killed before closing the file) or lies beyond the end of a
// file cut short. Stops at the first record that is incomplete or malformed and says where.
// Format: http://wiki.ros.org/Bags/Format/2.0 (records of header fields and data; chunks hold
// connection and message records, uncompressed or bz2/lz4-compressed).

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace omni {

// Why `path` must not be opened through its index with rosbag_storage, which allocates what a
// record's header length or a chunk's size field says before it checks it against the file: a
// top-level record that runs past the end of the file or has a header over 64 MiB, a chunk of
// more than 256 MiB uncompressed, a record inside an uncompressed chunk that runs past the chunk
// (rosbag_storage copies a message by its record's length), or an index_pos / chunk_pos that is
// not the start of a record.
// "" when those records are whole, and also when the file has no index (index_pos 0 or past the
// end: rosbag_storage refuses that itself, with its own reason) or no readable file header.
std::string index_record_problem(const std::string& path);

// The largest uncompressed chunk accepted (rosbag record writes 768 KiB chunks): no message of a
// bag can be longer.
inline constexpr std::uint32_t kMaxChunkBytes = 1u << 28;

class BagScanner {
 public:
  struct Connection {
    std::string topic, datatype, md5sum;
  };
  struct Message {
    std::uint32_t conn = 0;
    double time_s = 0.0;                 // the record's receive time
    const std::uint8_t* data = nullptr;  // serialized message, valid until the next call
    std::uint32_t size = 0;
  };

  // Opens `path` and reads the version line and the file header record. Throws BagError.
  explicit BagScanner(const std::string& path);

  // The next message record in file order; connection records met on the way are registered.
  // False at the end of the readable data (stop_reason() is "" when that was a clean end).
  bool next(Message& out);

  // Connection described by a record already met, or nullptr.
  const Connection* connection(std::uint32_t id) const;
  const std::map<std::uint32_t, Connection>& connections() const { return connections_; }

  // File offset up to which records were consumed (chunk by chunk).
  std::uint64_t offset() const { return pos_; }
  std::uint64_t file_size() const { return file_size_; }
  const std::string& stop_reason() const { return stop_reason_; }

 private:
  // Reads the next top-level record's header fields and data length; false at the end of the
  // file or (with stop_reason_ set) at a malformed or cut record.
  bool read_top_record(std::map<std::string, std::string>& fields, std::uint32_t& data_len);
  // Loads the next chunk's (uncompressed) records into chunk_; false when none is left.
  bool load_next_chunk();
  void stop(std::uint64_t at, const std::string& why);

  std::string path_;
  std::ifstream file_;
  std::uint64_t file_size_ = 0;
  std::uint64_t pos_ = 0;  // next top-level record
  std::map<std::uint32_t, Connection> connections_;
  std::vector<std::uint8_t> chunk_;       // records of the current chunk
  std::vector<std::uint8_t> compressed_;  // its compressed bytes
  std::size_t chunk_read_ = 0;            // next record within chunk_
  bool chunk_cut_ = false;                // the current chunk ends where the file does
  bool chunk_compressed_ = false;
  std::uint64_t chunk_pos_ = 0;  // file offset of the chunk's data
  bool done_ = false;
  std::string stop_reason_;
};

}  // namespace omni
