#include "io/ros1_bag_reader.h"

#include <algorithm>
#include <cstring>
#include <memory>
#include <optional>

#include "io/decompress.h"

namespace stereoped::io {
namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr size_t kMagicBytes = sizeof(kMagic) - 1;
// A record's header: a few fields, or a connection's (topic, type, md5sum, message definition:
// a few KB). Beyond this a header length is corrupt.
constexpr uint32_t kMaxHeaderBytes = 1u << 20;

enum Op : uint8_t {
  kMessageData = 0x02,
  kBagHeader = 0x03,
  kIndexData = 0x04,
  kChunk = 0x05,
  kChunkInfo = 0x06,
  kConnection = 0x07,
};

uint64_t LittleEndian(const uint8_t* p, size_t bytes) {
  uint64_t v = 0;
  for (size_t i = bytes; i-- > 0;) v = (v << 8) | p[i];
  return v;
}

// A record header's fields: `u32 length, name=value` repeated (ROS 1's connection header
// format, the values raw bytes).
using HeaderFields = std::map<std::string, std::string>;

// Throws std::invalid_argument with `why`; the caller's catch adds the file and the offset.
[[noreturn]] void Fail(const std::string& why) { throw std::invalid_argument(why); }

HeaderFields ParseFields(const uint8_t* p, size_t n) {
  HeaderFields f;
  size_t i = 0;
  while (i < n) {
    if (n - i < 4) Fail("a header field's length cut after " + std::to_string(n - i) + " bytes");
    const uint64_t len = LittleEndian(p + i, 4);
    i += 4;
    if (len > n - i) {
      Fail("a header field of " + std::to_string(len) + " bytes, " + std::to_string(n - i) +
           " left in the header");
    }
    const char* kv = reinterpret_cast<const char*>(p + i);
    const char* eq = static_cast<const char*>(std::memchr(kv, '=', len));
    if (eq == nullptr) Fail("a header field without '='");
    f[std::string(kv, eq)] = std::string(eq + 1, kv + len);
    i += len;
  }
  return f;
}

const std::string& Field(const HeaderFields& f, const char* name) {
  const auto it = f.find(name);
  if (it == f.end()) Fail(std::string("no '") + name + "' field");
  return it->second;
}

uint64_t FieldInt(const HeaderFields& f, const char* name, size_t bytes) {
  const std::string& v = Field(f, name);
  if (v.size() != bytes) {
    Fail(std::string("field '") + name + "' of " + std::to_string(v.size()) + " bytes, expected " +
         std::to_string(bytes));
  }
  return LittleEndian(reinterpret_cast<const uint8_t*>(v.data()), bytes);
}

uint8_t OpOf(const HeaderFields& f) { return static_cast<uint8_t>(FieldInt(f, "op", 1)); }

// One record read from a span of bytes (a chunk's data): its fields and its data.
struct SpanRecord {
  HeaderFields fields;
  const uint8_t* data = nullptr;
  uint32_t data_len = 0;
  size_t end = 0;  // the offset after it
};

SpanRecord RecordAt(const uint8_t* p, size_t n, size_t at) {
  SpanRecord r;
  if (at > n || n - at < 4) Fail("a record at " + std::to_string(at) + " past the chunk's end");
  const uint64_t header_len = LittleEndian(p + at, 4);
  if (header_len > n - at - 4) {
    Fail("a record header of " + std::to_string(header_len) + " bytes runs past the chunk's " +
         std::to_string(n) + " bytes");
  }
  r.fields = ParseFields(p + at + 4, header_len);
  const size_t data_at = at + 4 + header_len;
  if (n - data_at < 4) Fail("a record's data length past the chunk's end");
  const uint64_t data_len = LittleEndian(p + data_at, 4);
  if (data_len > n - data_at - 4) {
    Fail("a record's data of " + std::to_string(data_len) + " bytes runs past the chunk's " +
         std::to_string(n) + " bytes");
  }
  r.data = p + data_at + 4;
  r.data_len = static_cast<uint32_t>(data_len);
  r.end = data_at + 4 + data_len;
  return r;
}

// A connection record's data: a connection header (topic, type, md5sum, ...).
Ros1Connection ConnectionOf(const HeaderFields& header, const uint8_t* data, size_t n) {
  Ros1Connection c;
  c.id = static_cast<uint32_t>(FieldInt(header, "conn", 4));
  c.topic = Field(header, "topic");
  const HeaderFields info = ParseFields(data, n);
  c.type = Field(info, "type");
  c.md5sum = Field(info, "md5sum");
  return c;
}

}  // namespace

// The file's records, read with every length checked against the file.
class Ros1BagFile {
 public:
  Ros1BagFile(std::ifstream* file, uint64_t size) : file_(file), size_(size) {}

  // The record at `pos`: its fields, and its data's offset and length (the data not read unless
  // `data` is given).
  HeaderFields Header(uint64_t pos, uint64_t* data_pos, uint32_t* data_len) {
    const uint32_t header_len = U32At(pos, "record header length");
    if (header_len > kMaxHeaderBytes || header_len > size_ - pos - 4) {
      Fail("a record header of " + std::to_string(header_len) + " bytes (the file has " +
           std::to_string(size_ - pos - 4) + " after it)");
    }
    std::vector<uint8_t> header(header_len);
    ReadAt(pos + 4, header.data(), header_len);
    *data_pos = pos + 4 + header_len;
    *data_len = U32At(*data_pos, "record data length");
    *data_pos += 4;
    if (*data_len > size_ - *data_pos) {
      Fail("record data of " + std::to_string(*data_len) + " bytes (the file has " +
           std::to_string(size_ - *data_pos) + " after it)");
    }
    return ParseFields(header.data(), header.size());
  }

  void ReadAt(uint64_t pos, uint8_t* dst, uint64_t n) {
    if (pos > size_ || n > size_ - pos) Fail("a read past the file's end");
    file_->clear();
    file_->seekg(static_cast<std::streamoff>(pos));
    file_->read(reinterpret_cast<char*>(dst), static_cast<std::streamsize>(n));
    if (!*file_) Fail("the file cannot be read at byte " + std::to_string(pos));
  }

  uint64_t size() const { return size_; }

 private:
  uint32_t U32At(uint64_t pos, const char* what) {
    if (pos > size_ || size_ - pos < 4) Fail(std::string(what) + " past the file's end");
    uint8_t b[4];
    ReadAt(pos, b, 4);
    return static_cast<uint32_t>(LittleEndian(b, 4));
  }

  std::ifstream* file_;
  uint64_t size_;
};

Ros1BagReader::Ros1BagReader(std::string path, Ros1BagReaderOptions options)
    : path_(std::move(path)), options_(options) {
  file_.open(path_, std::ios::binary);
  if (!file_) throw std::invalid_argument(path_ + ": cannot be opened");
  file_.seekg(0, std::ios::end);
  file_size_ = static_cast<uint64_t>(file_.tellg());
  Ros1BagFile f(&file_, file_size_);
  uint64_t at = 0;
  try {
    char magic[kMagicBytes] = {};
    if (file_size_ < kMagicBytes) Fail("shorter than the bag format's first line");
    f.ReadAt(0, reinterpret_cast<uint8_t*>(magic), kMagicBytes);
    if (std::memcmp(magic, kMagic, kMagicBytes) != 0) {
      Fail("does not start with '#ROSBAG V2.0' (not a ROS 1 bag, or a format before 2.0)");
    }
    at = kMagicBytes;
    uint64_t data_pos = 0;
    uint32_t data_len = 0;
    const HeaderFields bag = f.Header(at, &data_pos, &data_len);
    if (OpOf(bag) != kBagHeader) Fail("the first record is not the bag header");
    if (bag.count("encryptor") > 0) {
      Fail("is encrypted (" + bag.at("encryptor") + "): this reader takes unencrypted bags");
    }
    const uint64_t index_pos = FieldInt(bag, "index_pos", 8);
    const uint64_t conn_count = FieldInt(bag, "conn_count", 4);
    const uint64_t chunk_count = FieldInt(bag, "chunk_count", 4);
    if (index_pos == 0) {
      Fail("has no index (its recording stopped before writing it): run `rosbag reindex` on it");
    }
    if (index_pos < data_pos + data_len || index_pos > file_size_) {  // == : no connections
      Fail("its index at byte " + std::to_string(index_pos) + " is outside the file");
    }
    // The connections and chunk infos at index_pos.
    at = index_pos;
    std::set<uint64_t> chunks;  // a chunk listed twice is read once
    for (uint64_t i = 0; i < conn_count + chunk_count; ++i) {
      const HeaderFields h = f.Header(at, &data_pos, &data_len);
      const uint8_t op = OpOf(h);
      if (op == kConnection) {
        if (data_len > kMaxHeaderBytes) {
          Fail("a connection header of " + std::to_string(data_len) + " bytes");
        }
        std::vector<uint8_t> data(data_len);
        f.ReadAt(data_pos, data.data(), data_len);
        const Ros1Connection c = ConnectionOf(h, data.data(), data.size());
        connections_[c.id] = c;
      } else if (op == kChunkInfo) {
        const uint64_t chunk_pos = FieldInt(h, "chunk_pos", 8);
        if (chunk_pos < kMagicBytes || chunk_pos >= index_pos) {
          Fail("a chunk info names a chunk at byte " + std::to_string(chunk_pos) +
               ", outside the data");
        }
        chunks.insert(chunk_pos);
      } else {
        Fail("record op " + std::to_string(op) + " in the index, expected a connection or a " +
             "chunk info");
      }
      at = data_pos + data_len;
    }
    // Each chunk's index records follow it: the time and offset of every message in it. The
    // chunks come in file order and do not overlap (chunk records nested in another's data
    // would each repeat the same index records: entries quadratic in the file's size).
    uint64_t previous_end = kMagicBytes;
    for (const uint64_t chunk_pos : chunks) {
      if (chunk_pos < previous_end) {
        Fail("the chunk at byte " + std::to_string(chunk_pos) +
             " lies inside the chunk or index before it");
      }
      at = chunk_pos;
      const HeaderFields chunk = f.Header(at, &data_pos, &data_len);
      if (OpOf(chunk) != kChunk) Fail("a chunk info names a record that is not a chunk");
      at = data_pos + data_len;
      while (at < index_pos) {
        const HeaderFields h = f.Header(at, &data_pos, &data_len);
        if (OpOf(h) != kIndexData) break;  // the next chunk
        if (FieldInt(h, "ver", 4) != 1) Fail("index data of a version other than 1");
        const uint32_t conn = static_cast<uint32_t>(FieldInt(h, "conn", 4));
        const uint64_t count = FieldInt(h, "count", 4);
        if (count * 12 != data_len) {
          Fail("index data of " + std::to_string(count) + " entries in " +
               std::to_string(data_len) + " bytes (12 each)");
        }
        if (connections_.count(conn) == 0) {
          Fail("index data for connection " + std::to_string(conn) + ", which the bag lists not");
        }
        std::vector<uint8_t> entries(data_len);
        f.ReadAt(data_pos, entries.data(), data_len);
        for (uint64_t e = 0; e < count; ++e) {
          Ros1MessageRef m;
          m.sec = static_cast<uint32_t>(LittleEndian(entries.data() + 12 * e, 4));
          m.nsec = static_cast<uint32_t>(LittleEndian(entries.data() + 12 * e + 4, 4));
          m.offset = static_cast<uint32_t>(LittleEndian(entries.data() + 12 * e + 8, 4));
          m.conn = conn;
          m.chunk_pos = chunk_pos;
          index_.push_back(m);
        }
        at = data_pos + data_len;
      }
      previous_end = at;
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path_ + ": not a readable ROS 1 bag (at byte " +
                                std::to_string(at) + ": " + e.what() + ")");
  }
  // Time order; equal times in file order (rosbag's View leaves their order open).
  std::sort(index_.begin(), index_.end(), [](const Ros1MessageRef& a, const Ros1MessageRef& b) {
    if (a.sec != b.sec) return a.sec < b.sec;
    if (a.nsec != b.nsec) return a.nsec < b.nsec;
    return a.chunk_pos != b.chunk_pos ? a.chunk_pos < b.chunk_pos : a.offset < b.offset;
  });
}

std::set<std::string> Ros1BagReader::topics() const {
  std::set<std::string> t;
  for (const auto& [id, c] : connections_) t.insert(c.topic);
  return t;
}

std::vector<Ros1MessageRef> Ros1BagReader::Messages(const std::set<std::string>& topics) const {
  std::vector<Ros1MessageRef> out;
  for (const Ros1MessageRef& m : index_) {
    if (topics.count(connections_.at(m.conn).topic) > 0) out.push_back(m);
  }
  return out;
}

void Ros1BagReader::ReadChunkData(uint64_t chunk_pos) {
  if (cached_chunk_ == chunk_pos) {
    if (!chunk_error_.empty()) Fail(chunk_error_);  // each broken chunk is decompressed once
    return;
  }
  cached_chunk_ = chunk_pos;
  chunk_error_.clear();
  try {
    Ros1BagFile f(&file_, file_size_);
    uint64_t data_pos = 0;
    uint32_t data_len = 0;
    const HeaderFields h = f.Header(chunk_pos, &data_pos, &data_len);
    const std::string& compression = Field(h, "compression");
    const uint64_t size = FieldInt(h, "size", 4);
    if (size > options_.max_chunk_bytes) {
      Fail("a chunk of " + std::to_string(size) + " bytes uncompressed, more than the " +
           std::to_string(options_.max_chunk_bytes) + " taken");
    }
    if (data_len > options_.max_chunk_bytes) {
      Fail("a chunk of " + std::to_string(data_len) + " bytes stored, more than the " +
           std::to_string(options_.max_chunk_bytes) + " taken");
    }
    if (compression != "none" && compression != "lz4" && compression != "bz2") {
      Fail("compression '" + compression + "' (this reader knows none, lz4 and bz2)");
    }
    if (compression == "none" && size != data_len) {
      Fail("an uncompressed chunk of " + std::to_string(data_len) + " bytes says " +
           std::to_string(size));
    }
    // Not zeroed first: a size that lies costs the allocation's address space, not its pages.
    chunk_.reset(new uint8_t[size]);
    chunk_size_ = size;
    if (compression == "none") {
      f.ReadAt(data_pos, chunk_.get(), data_len);
    } else {
      std::vector<uint8_t> stored(data_len);
      f.ReadAt(data_pos, stored.data(), data_len);
      const std::string why =
          compression == "lz4"
              ? DecompressLz4Frame(stored.data(), stored.size(), chunk_.get(), size)
              : DecompressBz2(stored.data(), stored.size(), chunk_.get(), size);
      if (!why.empty()) Fail(why);
    }
  } catch (const std::invalid_argument& e) {
    chunk_.reset();
    chunk_size_ = 0;
    chunk_error_ = e.what();
    throw;
  }
}

std::vector<uint8_t> Ros1BagReader::Read(const Ros1MessageRef& m) {
  try {
    ReadChunkData(m.chunk_pos);
    const SpanRecord r = RecordAt(chunk_.get(), chunk_size_, m.offset);
    if (OpOf(r.fields) != kMessageData) Fail("the index points at a record that is no message");
    if (FieldInt(r.fields, "conn", 4) != m.conn) {
      Fail("the index and the message disagree on its connection");
    }
    return std::vector<uint8_t>(r.data, r.data + r.data_len);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path_ + ": the chunk at byte " + std::to_string(m.chunk_pos) +
                                ": " + e.what());
  }
}

}  // namespace stereoped::io
