#include "io/mcap_reader.h"

#include <zstd.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "common/options_check.h"
#include "io/crc32.h"
#include "io/decompress.h"

namespace stereoped::io {
namespace {

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr uint64_t kRecordHeaderBytes = 9;  // opcode u8, content length u64
constexpr uint64_t kFooterContentBytes = 20;

// A field that runs past its record.
class FieldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

uint64_t LittleEndian(const uint8_t* p, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// The fields of one record's content, little endian and unaligned as the spec lays them out.
class Fields {
 public:
  Fields(const uint8_t* p, size_t n) : p_(p), n_(n) {}
  uint8_t U8(const char* what) { return static_cast<uint8_t>(Take(1, what)); }
  uint16_t U16(const char* what) { return static_cast<uint16_t>(Take(2, what)); }
  uint32_t U32(const char* what) { return static_cast<uint32_t>(Take(4, what)); }
  uint64_t U64(const char* what) { return Take(8, what); }
  std::string String(const char* what) {
    const uint32_t n = U32(what);
    const uint8_t* p = Span(n, what);
    return std::string(reinterpret_cast<const char*>(p), n);
  }
  // `n` bytes here, checked to be in the record.
  const uint8_t* Span(uint64_t n, const char* what) {
    if (n > n_ - i_) {
      throw FieldError(std::string(what) + " of " + std::to_string(n) + " bytes at byte " +
                       std::to_string(i_) + " runs past the record's " + std::to_string(n_) +
                       " bytes");
    }
    const uint8_t* p = p_ + i_;
    i_ += n;
    return p;
  }
  std::map<std::string, std::string> StringMap(const char* what) {
    const uint32_t bytes = U32(what);
    Fields inner(Span(bytes, what), bytes);
    std::map<std::string, std::string> m;
    while (inner.i_ < inner.n_) {
      std::string key = inner.String(what);
      m[std::move(key)] = inner.String(what);
    }
    return m;
  }
  size_t left() const { return n_ - i_; }
  size_t offset() const { return i_; }

 private:
  uint64_t Take(int bytes, const char* what) {
    return LittleEndian(Span(static_cast<uint64_t>(bytes), what), bytes);
  }
  const uint8_t* p_;
  size_t n_;
  size_t i_ = 0;
};

std::string Hex(uint32_t v) {
  char s[16];
  std::snprintf(s, sizeof(s), "0x%08x", v);
  return s;
}

// Decompresses `src` into exactly `dst_size` bytes; the error says how it did not.
void Decompress(const std::string& compression, const uint8_t* src, size_t n, uint8_t* dst,
                size_t dst_size) {
  if (compression.empty()) {
    if (n != dst_size) {
      throw FieldError("an uncompressed chunk of " + std::to_string(n) + " bytes says " +
                       std::to_string(dst_size) + " uncompressed");
    }
    if (n > 0) std::memcpy(dst, src, n);
    return;
  }
  if (compression == "zstd") {
    const unsigned long long content = ZSTD_getFrameContentSize(src, n);
    if (content == ZSTD_CONTENTSIZE_ERROR) throw FieldError("not a zstd frame");
    if (content != ZSTD_CONTENTSIZE_UNKNOWN && content != dst_size) {
      throw FieldError("its zstd frame holds " + std::to_string(content) +
                       " bytes, the chunk says " + std::to_string(dst_size));
    }
    const size_t r = ZSTD_decompress(dst, dst_size, src, n);
    if (ZSTD_isError(r)) {
      throw FieldError(std::string("zstd: ") + ZSTD_getErrorName(r) + " (the chunk says " +
                       std::to_string(dst_size) + " bytes uncompressed)");
    }
    if (r != dst_size) {
      throw FieldError("zstd gives " + std::to_string(r) + " bytes, the chunk says " +
                       std::to_string(dst_size));
    }
    return;
  }
  if (compression == "lz4") {
    const std::string why = DecompressLz4Frame(src, n, dst, dst_size);
    if (!why.empty()) throw FieldError(why);
    return;
  }
  throw FieldError("compression '" + compression + "' (this reader knows '', zstd and lz4)");
}

}  // namespace

void McapReaderOptions::Check() const {
  const common::Violation violated("McapReaderOptions");
  if (max_record_bytes < 1024) {
    violated("max_record_bytes", static_cast<double>(max_record_bytes), ">= 1024");
  }
}

const char* McapOpName(uint8_t op) {
  static const char* const kNames[] = {
      "invalid",  "Header",        "Footer",        "Schema",     "Channel",         "Message",
      "Chunk",    "MessageIndex",  "ChunkIndex",    "Attachment", "AttachmentIndex", "Statistics",
      "Metadata", "MetadataIndex", "SummaryOffset", "DataEnd"};
  return op < sizeof(kNames) / sizeof(kNames[0]) ? kNames[op] : "unknown";
}

McapReader::McapReader(std::string path, McapReaderOptions options)
    : path_(std::move(path)), options_(options) {
  options_.Check();
  file_.open(path_, std::ios::binary);
  if (!file_) throw std::invalid_argument(path_ + ": cannot open");
  file_.seekg(0, std::ios::end);
  file_size_ = static_cast<uint64_t>(file_.tellg());
  file_.seekg(0);
  uint8_t magic[8];
  if (file_size_ < sizeof(magic) || !file_.read(reinterpret_cast<char*>(magic), sizeof(magic)) ||
      std::memcmp(magic, kMagic, sizeof(magic)) != 0) {
    throw std::invalid_argument(path_ + ": not an MCAP file (no MCAP0 magic at byte 0)");
  }
  ReadSummary();
  Rewind();
}

void McapReader::Fail(const std::string& where, const std::string& why) const {
  throw std::invalid_argument(path_ + ": " + where + ": " + why);
}

bool McapReader::ReadRecord(uint8_t* op, std::vector<uint8_t>* content, uint64_t* record_offset) {
  *record_offset = pos_;
  ++record_number_;
  const std::string where =
      "record " + std::to_string(record_number_) + " at byte " + std::to_string(pos_);
  if (pos_ == file_size_) return false;
  if (file_size_ - pos_ < kRecordHeaderBytes) {
    Fail(where, "truncated: " + std::to_string(file_size_ - pos_) +
                    " bytes left, a record header takes 9");
  }
  uint8_t header[kRecordHeaderBytes];
  if (!file_.read(reinterpret_cast<char*>(header), sizeof(header))) Fail(where, "read error");
  *op = header[0];
  const uint64_t length = LittleEndian(header + 1, 8);
  if (*op == 0) Fail(where, "opcode 0 (not a record: corrupt or not MCAP)");
  if (length > file_size_ - pos_ - kRecordHeaderBytes) {
    Fail(where + " (" + McapOpName(*op) + ")", "truncated: its " + std::to_string(length) +
                                                   " bytes run past the file's end at byte " +
                                                   std::to_string(file_size_));
  }
  if (length > options_.max_record_bytes) {
    Fail(where + " (" + McapOpName(*op) + ")",
         std::to_string(length) + " bytes, more than McapReaderOptions::max_record_bytes " +
             std::to_string(options_.max_record_bytes));
  }
  content->resize(length);
  if (length > 0 &&
      !file_.read(reinterpret_cast<char*>(content->data()), static_cast<std::streamsize>(length))) {
    Fail(where, "read error");
  }
  pos_ += kRecordHeaderBytes + length;
  return true;
}

void McapReader::ReadSummary() {
  // The footer is the last record before the closing magic: opcode, length 20, 20 bytes.
  const uint64_t footer_bytes = kRecordHeaderBytes + kFooterContentBytes;
  if (file_size_ < 8 + footer_bytes + 8) return;
  const uint64_t footer_at = file_size_ - 8 - footer_bytes;
  uint8_t tail[kRecordHeaderBytes + kFooterContentBytes + 8];
  file_.seekg(static_cast<std::streamoff>(footer_at));
  if (!file_.read(reinterpret_cast<char*>(tail), sizeof(tail))) return;
  if (tail[0] != static_cast<uint8_t>(McapOp::kFooter) ||
      LittleEndian(tail + 1, 8) != kFooterContentBytes ||
      std::memcmp(tail + footer_bytes, kMagic, 8) != 0) {
    return;  // truncated or unfinished: the data section is read without a summary
  }
  const uint64_t summary_start = LittleEndian(tail + kRecordHeaderBytes, 8);
  if (summary_start == 0) return;
  if (summary_start < 8 || summary_start > footer_at) {
    Fail("footer at byte " + std::to_string(footer_at),
         "summary_start " + std::to_string(summary_start) + " outside the file's records");
  }
  pos_ = summary_start;
  file_.seekg(static_cast<std::streamoff>(pos_));
  std::vector<uint8_t> content;
  while (pos_ < footer_at) {
    uint8_t op = 0;
    uint64_t at = 0;
    ReadRecord(&op, &content, &at);
    const std::string where = "summary record at byte " + std::to_string(at);
    if (op == static_cast<uint8_t>(McapOp::kSchema)) {
      AddSchema(content.data(), content.size(), where);
    } else if (op == static_cast<uint8_t>(McapOp::kChannel)) {
      AddChannel(content.data(), content.size(), where);
    } else if (op == static_cast<uint8_t>(McapOp::kStatistics)) {
      try {
        Fields f(content.data(), content.size());
        McapStatistics s;
        s.message_count = f.U64("message_count");
        s.schema_count = f.U16("schema_count");
        s.channel_count = f.U32("channel_count");
        s.attachment_count = f.U32("attachment_count");
        s.metadata_count = f.U32("metadata_count");
        s.chunk_count = f.U32("chunk_count");
        s.message_start_time_ns = f.U64("message_start_time");
        s.message_end_time_ns = f.U64("message_end_time");
        const uint32_t bytes = f.U32("channel_message_counts");
        Fields m(f.Span(bytes, "channel_message_counts"), bytes);
        while (m.left() > 0) {
          const uint16_t channel = m.U16("channel id");
          s.channel_message_counts[channel] = m.U64("message count");
        }
        statistics_ = s;
      } catch (const FieldError& e) {
        Fail(where + " (Statistics)", e.what());
      }
    }
  }
  if (pos_ != footer_at) Fail("summary section", "its last record runs into the footer");
}

void McapReader::Rewind() {
  file_.clear();
  file_.seekg(8);
  pos_ = 8;
  record_number_ = 0;
  section_ = Section::kData;
  record_counts_.clear();
  chunk_.clear();
  chunk_pos_ = 0;
  data_crc_ = Crc32(0, kMagic, sizeof(kMagic));
  uint8_t op = 0;
  uint64_t at = 0;
  if (!ReadRecord(&op, &record_, &at)) Fail("byte 8", "truncated: no header record");
  if (op != static_cast<uint8_t>(McapOp::kHeader)) {
    Fail("record 1 at byte 8", std::string("a ") + McapOpName(op) + " record, expected Header");
  }
  ++record_counts_[op];
  uint8_t head[kRecordHeaderBytes] = {op};
  for (int i = 0; i < 8; ++i) head[1 + i] = static_cast<uint8_t>(record_.size() >> (8 * i));
  data_crc_ = Crc32(Crc32(data_crc_, head, sizeof(head)), record_.data(), record_.size());
  try {
    Fields f(record_.data(), record_.size());
    profile_ = f.String("profile");
    library_ = f.String("library");
  } catch (const FieldError& e) {
    Fail("record 1 at byte 8 (Header)", e.what());
  }
}

void McapReader::AddSchema(const uint8_t* p, size_t n, const std::string& where) {
  try {
    Fields f(p, n);
    McapSchema s;
    s.id = f.U16("id");
    s.name = f.String("name");
    s.encoding = f.String("encoding");
    const uint32_t bytes = f.U32("data");
    const uint8_t* data = f.Span(bytes, "data");
    s.data.assign(reinterpret_cast<const char*>(data), bytes);
    if (s.id == 0) throw FieldError("schema id 0 (reserved for 'no schema')");
    schemas_[s.id] = std::move(s);
  } catch (const FieldError& e) {
    Fail(where + " (Schema)", e.what());
  }
}

void McapReader::AddChannel(const uint8_t* p, size_t n, const std::string& where) {
  try {
    Fields f(p, n);
    McapChannel c;
    c.id = f.U16("id");
    c.schema_id = f.U16("schema_id");
    c.topic = f.String("topic");
    c.message_encoding = f.String("message_encoding");
    c.metadata = f.StringMap("metadata");
    channels_[c.id] = std::move(c);
  } catch (const FieldError& e) {
    Fail(where + " (Channel)", e.what());
  }
}

void McapReader::ParseMessage(const uint8_t* p, size_t n, std::string where, McapMessage* m) const {
  try {
    Fields f(p, n);
    m->channel_id = f.U16("channel_id");
    m->sequence = f.U32("sequence");
    m->log_time_ns = f.U64("log_time");
    m->publish_time_ns = f.U64("publish_time");
    m->size = f.left();
    m->data = f.Span(m->size, "data");
  } catch (const FieldError& e) {
    Fail(where + " (Message)", e.what());
  }
  if (channels_.count(m->channel_id) == 0) {
    Fail(where + " (Message)",
         "channel " + std::to_string(m->channel_id) + ", which no Channel record defined before");
  }
  m->where = std::move(where);
}

void McapReader::LoadChunk(const std::vector<uint8_t>& content, const std::string& where) {
  try {
    Fields f(content.data(), content.size());
    f.U64("message_start_time");
    f.U64("message_end_time");
    const uint64_t uncompressed_size = f.U64("uncompressed_size");
    const uint32_t crc = f.U32("uncompressed_crc");
    const std::string compression = f.String("compression");
    const uint64_t bytes = f.U64("records");
    const uint8_t* records = f.Span(bytes, "records");
    if (uncompressed_size > options_.max_record_bytes) {
      throw FieldError("uncompressed_size " + std::to_string(uncompressed_size) +
                       ", more than McapReaderOptions::max_record_bytes " +
                       std::to_string(options_.max_record_bytes));
    }
    // A compressed chunk far larger than its content says lies about one of the two; no codec
    // here expands data by more than a small factor plus its frame header.
    if (compression.empty() && bytes != uncompressed_size) {
      throw FieldError("uncompressed chunk of " + std::to_string(bytes) + " bytes says " +
                       std::to_string(uncompressed_size));
    }
    chunk_.resize(uncompressed_size);
    Decompress(compression, records, bytes, chunk_.data(), chunk_.size());
    if (options_.check_crcs && crc != 0) {
      const uint32_t actual = Crc32(0, chunk_.data(), chunk_.size());
      if (actual != crc) {
        throw FieldError("uncompressed CRC " + Hex(actual) + ", the chunk says " + Hex(crc));
      }
    }
  } catch (const FieldError& e) {
    chunk_.clear();
    Fail(where + " (Chunk)", e.what());
  }
  chunk_pos_ = 0;
  chunk_record_ = 0;
  chunk_where_ = where;
}

bool McapReader::Next(McapMessage* message) {
  while (true) {
    if (chunk_pos_ < chunk_.size()) {
      ++chunk_record_;
      const std::string where = chunk_where_ + " (Chunk), its record " +
                                std::to_string(chunk_record_) + " at byte " +
                                std::to_string(chunk_pos_) + " of its records";
      const size_t left = chunk_.size() - chunk_pos_;
      if (left < kRecordHeaderBytes) {
        Fail(where, std::to_string(left) + " bytes left, a record header takes 9");
      }
      const uint8_t op = chunk_[chunk_pos_];
      const uint64_t length = LittleEndian(chunk_.data() + chunk_pos_ + 1, 8);
      if (op == 0) Fail(where, "opcode 0 (not a record)");
      if (length > left - kRecordHeaderBytes) {
        Fail(where + " (" + McapOpName(op) + ")",
             "its " + std::to_string(length) + " bytes run past the chunk's end");
      }
      const uint8_t* content = chunk_.data() + chunk_pos_ + kRecordHeaderBytes;
      chunk_pos_ += kRecordHeaderBytes + length;
      ++record_counts_[op];
      if (op == static_cast<uint8_t>(McapOp::kSchema)) {
        AddSchema(content, length, where);
      } else if (op == static_cast<uint8_t>(McapOp::kChannel)) {
        AddChannel(content, length, where);
      } else if (op == static_cast<uint8_t>(McapOp::kMessage)) {
        ParseMessage(content, length, where, message);
        return true;
      }
      continue;
    }
    if (section_ != Section::kData) return false;
    uint8_t op = 0;
    uint64_t at = 0;
    const uint32_t crc_before = data_crc_;
    if (!ReadRecord(&op, &record_, &at)) {
      Fail("byte " + std::to_string(pos_),
           "truncated: the file ends before its data section does (no DataEnd record)");
    }
    uint8_t head[kRecordHeaderBytes] = {op};
    for (int i = 0; i < 8; ++i) head[1 + i] = static_cast<uint8_t>(record_.size() >> (8 * i));
    data_crc_ = Crc32(Crc32(data_crc_, head, sizeof(head)), record_.data(), record_.size());
    ++record_counts_[op];
    const std::string where =
        "record " + std::to_string(record_number_) + " at byte " + std::to_string(at);
    switch (static_cast<McapOp>(op)) {
      case McapOp::kSchema:
        AddSchema(record_.data(), record_.size(), where);
        break;
      case McapOp::kChannel:
        AddChannel(record_.data(), record_.size(), where);
        break;
      case McapOp::kMessage:
        ParseMessage(record_.data(), record_.size(), where, message);
        return true;
      case McapOp::kChunk:
        LoadChunk(record_, where);
        break;
      case McapOp::kDataEnd: {
        uint32_t expected = 0;
        try {
          expected = Fields(record_.data(), record_.size()).U32("data_section_crc");
        } catch (const FieldError& e) {
          Fail(where + " (DataEnd)", e.what());
        }
        if (options_.check_crcs && expected != 0 && expected != crc_before) {
          Fail(where + " (DataEnd)",
               "data section CRC " + Hex(crc_before) + ", the file says " + Hex(expected));
        }
        section_ = Section::kSummary;
        summary_start_ = pos_;
        summary_crc_ = 0;
        return false;
      }
      case McapOp::kFooter:
        Fail(where, "a Footer before the DataEnd record");
      default:
        break;  // indexes, attachments, metadata and unknown records: skipped
    }
  }
}

void McapReader::ReadToEnd() {
  McapMessage m;
  while (Next(&m)) {
  }
  while (section_ == Section::kSummary) {
    uint8_t op = 0;
    uint64_t at = 0;
    if (!ReadRecord(&op, &record_, &at)) {
      Fail("byte " + std::to_string(pos_), "truncated: the file ends before its footer");
    }
    const std::string where = "record " + std::to_string(record_number_) + " at byte " +
                              std::to_string(at) + " (" + McapOpName(op) + ")";
    ++record_counts_[op];
    uint8_t head[kRecordHeaderBytes] = {op};
    for (int i = 0; i < 8; ++i) head[1 + i] = static_cast<uint8_t>(record_.size() >> (8 * i));
    if (op != static_cast<uint8_t>(McapOp::kFooter)) {
      summary_crc_ = Crc32(Crc32(summary_crc_, head, sizeof(head)), record_.data(), record_.size());
      continue;
    }
    uint64_t summary_start = 0;
    uint32_t crc = 0;
    try {
      Fields f(record_.data(), record_.size());
      summary_start = f.U64("summary_start");
      f.U64("summary_offset_start");
      crc = f.U32("summary_crc");
    } catch (const FieldError& e) {
      Fail(where, e.what());
    }
    // The summary CRC covers the summary records and the footer up to its own crc field.
    summary_crc_ = Crc32(Crc32(summary_crc_, head, sizeof(head)), record_.data(), 16);
    if (options_.check_crcs && crc != 0 && summary_start == summary_start_ && crc != summary_crc_) {
      Fail(where, "summary CRC " + Hex(summary_crc_) + ", the footer says " + Hex(crc));
    }
    uint8_t magic[8];
    if (file_size_ - pos_ != sizeof(magic) ||
        !file_.read(reinterpret_cast<char*>(magic), sizeof(magic)) ||
        std::memcmp(magic, kMagic, sizeof(magic)) != 0) {
      Fail(where, "not followed by the closing magic and the file's end");
    }
    section_ = Section::kDone;
  }
}

}  // namespace stereoped::io
