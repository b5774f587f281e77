#include "scan.hpp"

#include <rosbag/chunked_file.h>
#include <rosbag/constants.h>
#include <rosbag/exceptions.h>

#include <cerrno>
#include <cstring>
#include <set>
#include <string_view>

#include "radar_io/bag/reader.hpp"

namespace omni {

namespace {

using Fields = std::map<std::string, std::string>;
constexpr char kVersionLine[] = "#ROSBAG V2.0\n";
constexpr std::uint32_t kMaxHeaderBytes = 1u << 26;
// kMaxChunkBytes (scan.hpp) bounds a compressed chunk's size field (--chunksize is given in KiB):
// a corrupt size must not allocate gigabytes.

// Header bytes (repeated u32 length + "name=value") into fields; false for a field that runs past
// the header or has no '='. Not cpp_common's ros::Header::parse, which trusts each field's length
// and reads past the buffer (fuzz_bag's find: a heap-buffer-overflow on a corrupt connection record).
bool parse_fields(const std::uint8_t* data, std::uint32_t size, Fields& out) {
  out.clear();
  std::size_t pos = 0;
  while (pos < size) {
    if (size - pos < 4) return false;
    std::uint32_t len = 0;
    std::memcpy(&len, data + pos, 4);
    pos += 4;
    if (len > size - pos) return false;
    const std::string_view f(reinterpret_cast<const char*>(data + pos), len);
    pos += len;
    const std::size_t eq = f.find('=');
    if (eq == std::string_view::npos) return false;
    out[std::string(f.substr(0, eq))] = std::string(f.substr(eq + 1));
  }
  return true;
}

template <class T>
bool field(const Fields& fields, const std::string& name, T& value) {
  const auto it = fields.find(name);
  if (it == fields.end() || it->second.size() != sizeof(T)) return false;
  std::memcpy(&value, it->second.data(), sizeof(T));
  return true;
}

std::uint32_t u32_at(const std::uint8_t* p) {
  std::uint32_t v = 0;
  std::memcpy(&v, p, 4);
  return v;
}

}  // namespace

namespace {

// The records of an uncompressed chunk's data (data_len bytes from byte `begin`): each header and
// data length must end within it. Empty when they do.
std::string chunk_record_problem(std::ifstream& file, std::uint64_t begin, std::uint32_t data_len) {
  std::uint64_t at = 0;
  while (at < data_len) {
    std::uint8_t len[4];
    if (data_len - at < 8) return "a record at byte " + std::to_string(begin + at) + " is cut off by the chunk's end";
    file.seekg(static_cast<std::streamoff>(begin + at));
    if (!file.read(reinterpret_cast<char*>(len), 4)) return "read error at byte " + std::to_string(begin + at);
    const std::uint32_t header_len = u32_at(len);
    if (header_len > data_len - at - 8)
      return "the record at byte " + std::to_string(begin + at) + " has a header past the chunk's end";
    file.seekg(static_cast<std::streamoff>(begin + at + 4 + header_len));
    if (!file.read(reinterpret_cast<char*>(len), 4)) return "read error at byte " + std::to_string(begin + at);
    const std::uint32_t record_data = u32_at(len);
    if (record_data > data_len - at - 8 - header_len)
      return "the record at byte " + std::to_string(begin + at) + " has " + std::to_string(record_data) +
             " bytes of data, past the chunk's end";
    at += 8ull + header_len + record_data;
  }
  return "";
}

}  // namespace

std::string index_record_problem(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return "";
  file.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(file.tellg());
  std::uint64_t pos = sizeof kVersionLine - 1;
  std::uint64_t index_pos = 0;
  std::set<std::uint64_t> starts, chunk_positions;
  std::vector<std::uint8_t> header;
  for (bool first = true; pos < size; first = false) {
    std::uint8_t len[4];
    file.seekg(static_cast<std::streamoff>(pos));
    if (size - pos < 8 || !file.read(reinterpret_cast<char*>(len), 4))
      return "a record at byte " + std::to_string(pos) + " is cut off by the end of the file";
    const std::uint32_t header_len = u32_at(len);
    if (header_len > kMaxHeaderBytes || size - pos - 8 < header_len)
      return "the record at byte " + std::to_string(pos) + " has a header of " + std::to_string(header_len) +
             " bytes, beyond the file or 64 MiB";
    header.resize(header_len + 4u);
    if (!file.read(reinterpret_cast<char*>(header.data()), static_cast<std::streamsize>(header.size())))
      return "read error at byte " + std::to_string(pos);
    const std::uint32_t data_len = u32_at(header.data() + header_len);
    if (size - pos - 8 - header_len < data_len)
      return "the record at byte " + std::to_string(pos) + " has data running past the end of the file";
    Fields fields;
    std::uint8_t op = 0;
    if (!parse_fields(header.data(), header_len, fields) || !field(fields, rosbag::OP_FIELD_NAME, op))
      return "the record at byte " + std::to_string(pos) + " has a malformed header";
    if (first) {
      if (op != rosbag::OP_FILE_HEADER || !field(fields, rosbag::INDEX_POS_FIELD_NAME, index_pos)) return "";
      if (index_pos == 0 || index_pos >= size) return "";  // no index: rosbag_storage says so itself
    }
    std::uint32_t chunk_size = 0;
    if (op == rosbag::OP_CHUNK && field(fields, rosbag::SIZE_FIELD_NAME, chunk_size) && chunk_size > kMaxChunkBytes)
      return "the chunk at byte " + std::to_string(pos) + " claims " + std::to_string(chunk_size) +
             " bytes uncompressed";
    const auto compression = fields.find(rosbag::COMPRESSION_FIELD_NAME);
    if (op == rosbag::OP_CHUNK && compression != fields.end() && compression->second == rosbag::COMPRESSION_NONE) {
      // rosbag_storage copies a message's data by the length its record gives, unchecked
      // against the chunk (fuzz_bag's find: a 2.7 GB allocation): every record inside an
      // uncompressed chunk must end within it.
      const std::uint64_t chunk_data = pos + 8ull + header_len;
      const std::string inner = chunk_record_problem(file, chunk_data, data_len);
      if (!inner.empty()) return "the chunk at byte " + std::to_string(pos) + ": " + inner;
    }
    std::uint64_t chunk_pos = 0;
    if (op == rosbag::OP_CHUNK_INFO && field(fields, rosbag::CHUNK_POS_FIELD_NAME, chunk_pos))
      chunk_positions.insert(chunk_pos);
    starts.insert(pos);
    pos += 8ull + header_len + data_len;
  }
  if (!starts.count(index_pos)) return "index_pos " + std::to_string(index_pos) + " is not the start of a record";
  for (const std::uint64_t c : chunk_positions)
    if (!starts.count(c)) return "chunk_pos " + std::to_string(c) + " is not the start of a record";
  return "";
}

BagScanner::BagScanner(const std::string& path) : path_(path) {
  file_.open(path, std::ios::binary);
  if (!file_) throw BagError(path + ": cannot open: " + std::strerror(errno));
  file_.seekg(0, std::ios::end);
  file_size_ = static_cast<std::uint64_t>(file_.tellg());
  file_.seekg(0);
  char version[sizeof kVersionLine - 1] = {};
  file_.read(version, sizeof version);
  if (!file_ || std::memcmp(version, kVersionLine, sizeof version) != 0)
    throw BagError(path + ": not a ROS bag v2.0 (the file does not start with '#ROSBAG V2.0')");
  pos_ = sizeof version;
  Fields fields;
  std::uint32_t data_len = 0;
  std::uint8_t op = 0;
  if (!read_top_record(fields, data_len) || !field(fields, rosbag::OP_FIELD_NAME, op) || op != rosbag::OP_FILE_HEADER)
    throw BagError(path + ": no bag file header record after the version line");
  // Its data is padding; a file cut inside it holds no records (fuzz_bag's find: skipping past
  // the end made progress() exceed 1 and the size checks below wrap around).
  if (data_len > file_size_ - pos_) {
    pos_ = file_size_;
    stop(pos_, "the file ends inside the bag file header record (no records follow)");
  } else {
    pos_ += data_len;
  }
}

void BagScanner::stop(std::uint64_t at, const std::string& why) {
  done_ = true;
  stop_reason_ = "byte " + std::to_string(at) + " of " + std::to_string(file_size_) + ": " + why;
}

bool BagScanner::read_top_record(Fields& fields, std::uint32_t& data_len) {
  const std::uint64_t start = pos_;
  std::uint8_t len_bytes[4];
  if (file_size_ - pos_ < 4) return stop(start, "file ends inside a record header"), false;
  file_.seekg(static_cast<std::streamoff>(pos_));
  file_.read(reinterpret_cast<char*>(len_bytes), 4);
  const std::uint32_t header_len = u32_at(len_bytes);
  if (header_len > kMaxHeaderBytes)
    return stop(start, "malformed record (header length " + std::to_string(header_len) + ")"), false;
  if (file_size_ - pos_ < 8ull + header_len) return stop(start, "file ends inside a record header"), false;
  std::vector<std::uint8_t> header(header_len + 4u);
  file_.read(reinterpret_cast<char*>(header.data()), static_cast<std::streamsize>(header.size()));
  if (!file_) return stop(start, std::string("read error: ") + std::strerror(errno)), false;
  if (!parse_fields(header.data(), header_len, fields)) return stop(start, "malformed record header"), false;
  data_len = u32_at(header.data() + header_len);
  pos_ += 8ull + header_len;
  return true;
}

bool BagScanner::load_next_chunk() {
  while (!done_) {
    if (pos_ == file_size_) return done_ = true, false;
    const std::uint64_t record_pos = pos_;
    Fields fields;
    std::uint32_t data_len = 0;
    std::uint8_t op = 0;
    if (!read_top_record(fields, data_len)) return false;
    if (!field(fields, rosbag::OP_FIELD_NAME, op)) return stop(record_pos, "record without op field"), false;
    const std::uint64_t available = file_size_ - pos_;
    if (op == rosbag::OP_CHUNK) {
      std::string compression;
      std::uint32_t size = 0;
      if (fields.count(rosbag::COMPRESSION_FIELD_NAME)) compression = fields.at(rosbag::COMPRESSION_FIELD_NAME);
      const bool cut = data_len == 0 || data_len > available;  // a killed recorder leaves size 0
      chunk_pos_ = pos_;
      chunk_read_ = 0;
      file_.seekg(static_cast<std::streamoff>(pos_));
      if (compression == rosbag::COMPRESSION_NONE) {
        chunk_.resize(cut ? available : data_len);
        file_.read(reinterpret_cast<char*>(chunk_.data()), static_cast<std::streamsize>(chunk_.size()));
        chunk_cut_ = cut;
        chunk_compressed_ = false;
        pos_ += chunk_.size();
        return true;
      }
      if (compression != rosbag::COMPRESSION_BZ2 && compression != rosbag::COMPRESSION_LZ4)
        return stop(record_pos, "chunk with unknown compression '" + compression + "'"), false;
      if (cut)
        return stop(record_pos,
                    compression + " chunk cut short (the recording stopped inside it): its messages are lost"),
               false;
      if (!field(fields, rosbag::SIZE_FIELD_NAME, size)) return stop(record_pos, "chunk without size field"), false;
      if (size > kMaxChunkBytes)
        return stop(record_pos, compression + " chunk of " + std::to_string(size) + " bytes uncompressed (over " +
                                    std::to_string(kMaxChunkBytes) + ": corrupt size field)"),
               false;
      compressed_.resize(data_len);
      file_.read(reinterpret_cast<char*>(compressed_.data()), data_len);
      chunk_.resize(size);
      try {
        rosbag::ChunkedFile decompressor;
        decompressor.decompress(
            compression == rosbag::COMPRESSION_LZ4 ? rosbag::compression::LZ4 : rosbag::compression::BZ2, chunk_.data(),
            size, compressed_.data(), data_len);
      } catch (const rosbag::BagException& e) {
        return stop(record_pos, compression + " chunk does not decompress: " + e.what()), false;
      }
      chunk_cut_ = false;
      chunk_compressed_ = true;
      pos_ += data_len;
      return true;
    }
    if (data_len > available) return stop(record_pos, "file ends inside the index records"), false;
    if (op == rosbag::OP_CONNECTION) {
      std::vector<std::uint8_t> data(data_len);
      file_.seekg(static_cast<std::streamoff>(pos_));
      file_.read(reinterpret_cast<char*>(data.data()), data_len);
      std::uint32_t conn = 0;
      Fields header;
      if (field(fields, rosbag::CONNECTION_FIELD_NAME, conn) && parse_fields(data.data(), data_len, header) &&
          !connections_.count(conn))
        connections_[conn] = {fields[rosbag::TOPIC_FIELD_NAME], header["type"], header["md5sum"]};
    } else if (op != rosbag::OP_INDEX_DATA && op != rosbag::OP_CHUNK_INFO) {
      return stop(record_pos, "unknown record op " + std::to_string(op)), false;
    }
    pos_ += data_len;
  }
  return false;
}

bool BagScanner::next(Message& out) {
  while (!done_) {
    if (chunk_read_ >= chunk_.size()) {
      if (chunk_cut_) {
        chunk_cut_ = false;
        return stop(file_size_, "the file ends inside the chunk starting at byte " + std::to_string(chunk_pos_) +
                                    " (the recording stopped there; every whole message before it was read)"),
               false;
      }
      if (!load_next_chunk()) return false;
      continue;
    }
    // One record inside the chunk: u32 header length, header, u32 data length, data.
    const std::uint8_t* p = chunk_.data() + chunk_read_;
    const std::size_t left = chunk_.size() - chunk_read_;
    const std::uint64_t at = chunk_compressed_ ? chunk_pos_ : chunk_pos_ + chunk_read_;
    const std::uint32_t header_len = left >= 4 ? u32_at(p) : 0;
    const bool whole = left >= 8 && header_len <= left - 8 && u32_at(p + 4 + header_len) <= left - 8 - header_len;
    if (!whole) {
      return stop(at, chunk_cut_ ? "the file ends inside a message record (the recording stopped there)"
                                 : "a record overruns its chunk (corrupt chunk)"),
             false;
    }
    const std::uint32_t data_len = u32_at(p + 4 + header_len);
    const std::uint8_t* data = p + 8 + header_len;
    chunk_read_ += 8ull + header_len + data_len;
    Fields fields;
    std::uint8_t op = 0;
    std::uint32_t conn = 0;
    if (!parse_fields(p + 4, header_len, fields) || !field(fields, rosbag::OP_FIELD_NAME, op) ||
        !field(fields, rosbag::CONNECTION_FIELD_NAME, conn))
      return stop(at, "malformed record header inside a chunk"), false;
    if (op == rosbag::OP_CONNECTION) {
      Fields header;
      if (!parse_fields(data, data_len, header)) return stop(at, "malformed connection record"), false;
      connections_[conn] = {fields[rosbag::TOPIC_FIELD_NAME], header["type"], header["md5sum"]};
    } else if (op == rosbag::OP_MSG_DATA) {
      std::uint32_t time[2] = {0, 0};  // sec, nsec
      if (!field(fields, rosbag::TIME_FIELD_NAME, time)) return stop(at, "message record without time"), false;
      out = {conn, time[0] + 1e-9 * time[1], data, data_len};
      return true;
    }
  }
  return false;
}

const BagScanner::Connection* BagScanner::connection(std::uint32_t id) const {
  const auto it = connections_.find(id);
  return it == connections_.end() ? nullptr : &it->second;
}

}  // namespace omni
