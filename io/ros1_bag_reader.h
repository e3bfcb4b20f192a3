#pragma once
// A ROS 1 bag (format 2.0, what rosbag record writes) read by our own code, no ROS needed: its
// bag header, the connections and chunk infos at index_pos, each chunk's index records, and the
// messages themselves from chunks stored plain, lz4 (roslz4's LZ4 frames) or bz2. The file is
// untrusted: every length is checked against the file, the record and the chunk before anything
// is allocated (rosbag_storage trusts them: a corrupt connection record made it allocate 2.3 GB,
// tests/fuzz/corpus/ros1_bag). Messages come in time order, as rosbag's View gives them (equal
// times in file order, which View leaves open). A bag whose recording was killed before it wrote
// its index is refused with rosbag's own remedy (`rosbag reindex`).

#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace stereoped::io {

struct Ros1Connection {
  uint32_t id = 0;
  std::string topic, type, md5sum;
};

// One message as the index places it: its time, connection and where its record is.
struct Ros1MessageRef {
  uint32_t sec = 0, nsec = 0;
  uint32_t conn = 0;
  uint64_t chunk_pos = 0;  // the chunk record's offset in the file
  uint32_t offset = 0;     // the message record's offset in the chunk's uncompressed data
  double time_s() const { return sec + nsec * 1e-9; }
};

struct Ros1BagReaderOptions {
  // The largest chunk taken, uncompressed (rosbag record's default chunks are 768 KB; a chunk
  // holds at least one whole message, so this bounds a message too).
  uint64_t max_chunk_bytes = uint64_t{1} << 30;
};

class Ros1BagReader {
 public:
  // Opens the bag and reads its index. Throws std::invalid_argument naming the file and the
  // record (its offset) that does not hold what it says.
  explicit Ros1BagReader(std::string path, Ros1BagReaderOptions options = {});

  const std::string& path() const { return path_; }
  const std::map<uint32_t, Ros1Connection>& connections() const { return connections_; }
  std::set<std::string> topics() const;

  // The messages on `topics`, in time order (equal times in file order).
  std::vector<Ros1MessageRef> Messages(const std::set<std::string>& topics) const;
  // A message's serialized bytes (ROS 1's serialization). Throws std::invalid_argument naming
  // the file, the chunk and the problem.
  std::vector<uint8_t> Read(const Ros1MessageRef& m);

 private:
  void ReadChunkData(uint64_t chunk_pos);

  std::string path_;
  Ros1BagReaderOptions options_;
  std::ifstream file_;
  uint64_t file_size_ = 0;
  std::map<uint32_t, Ros1Connection> connections_;
  std::vector<Ros1MessageRef> index_;   // every message of every connection, in time order
  uint64_t cached_chunk_ = UINT64_MAX;  // the chunk last read: its data, or why it has none
  std::unique_ptr<uint8_t[]> chunk_;
  size_t chunk_size_ = 0;
  std::string chunk_error_;
};

}  // namespace stereoped::io
