#include "bag_file_check.h"

#include <algorithm>

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <vector>

namespace pdt {

namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kMagicLen = sizeof(kMagic) - 1;

std::uint32_t le32(const char* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

std::uint64_t le64(const char* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

// The value of header field `name` ("op", "compression", "size"), or "" when absent.
std::string headerField(const char* header, std::size_t size, const char* name) {
  const std::size_t n = std::strlen(name);
  for (std::size_t pos = 0; pos + 4 <= size;) {
    const std::uint32_t len = le32(header + pos);
    if (len > size - pos - 4) return "";
    const char* field = header + pos + 4;
    if (len > n && std::memcmp(field, name, n) == 0 && field[n] == '=') {
      return std::string(field + n + 1, len - n - 1);
    }
    pos += 4 + len;
  }
  return "";
}

std::string headerField(const std::vector<char>& header, const char* name) {
  return headerField(header.data(), header.size(), name);
}

// A connection record (op 0x07) carries a second header as its data (topic, type, md5sum,
// message definition), which rosbag parses the same way.
bool isConnection(const char* header, std::size_t size) {
  return headerField(header, size, "op") == std::string(1, '\x07');
}

// The bag header record's index_pos field (format 2.0: a header of len-prefixed
// "name=value" fields right after the version line), or false when it cannot be read.
bool readIndexPos(std::ifstream& f, std::uint64_t& index_pos) {
  char len_bytes[4];
  if (!f.read(len_bytes, 4)) return false;
  const std::uint32_t len = le32(len_bytes);
  if (len == 0 || len > 4096) return false;
  std::vector<char> header(len);
  if (!f.read(header.data(), len)) return false;
  const std::string value = headerField(header, "index_pos");
  if (value.size() != 8) return false;
  index_pos = le64(value.data());
  return true;
}

// What is wrong with a record header's fields ("" = nothing): each is <len>name=value and
// lies inside the header. rosbag's ros::Header::parse over-reads the heap on a field that
// does not (found by pdt_fuzz_bag_input in chunk records and in connection records).
std::string checkHeaderFields(const char* h, std::size_t len) {
  for (std::size_t f = 0; f < len;) {
    if (len - f < 4) return "has a cut-off header field";
    const std::uint32_t field = le32(h + f);
    if (field > len - f - 4) return "has a header field past its header";
    if (std::memchr(h + f + 4, '=', field) == nullptr) return "has a header field without '='";
    f += 4 + field;
  }
  return "";
}

// The records inside a chunk's (decompressed) data: the same <len><header><len><data> walk
// as the file's, and every header's fields inside their header. rosbag parses these without
// checking a header's length against the chunk (a heap over-read on a corrupt one).
// `starts`: the offset of each record, in order (what the index records point at).
std::string checkChunkRecords(const std::vector<char>& data, std::uint64_t chunk_pos,
                              std::vector<std::uint32_t>& starts) {
  starts.clear();
  const auto at = [&](std::size_t p) {
    return "it is corrupt: the chunk at byte " + std::to_string(chunk_pos) +
           " holds a record at offset " + std::to_string(p) + " that ";
  };
  for (std::size_t pos = 0; pos < data.size();) {
    const std::size_t record = pos;
    starts.push_back(static_cast<std::uint32_t>(record));
    bool connection = false;
    for (int part = 0; part < 2; ++part) {
      if (data.size() - pos < 4) return at(record) + "is cut off";
      const std::uint32_t len = le32(&data[pos]);
      pos += 4;
      if (len > data.size() - pos) return at(record) + "runs past the chunk's end";
      if (part == 0 || connection) {
        if (std::string why = checkHeaderFields(&data[pos], len); !why.empty()) {
          return at(record) + why;
        }
      }
      if (part == 0) connection = isConnection(&data[pos], len);
      pos += len;
    }
  }
  return "";
}

// A chunk's data decompressed into `out` (its header's size), or why it cannot be.
std::string decompressChunk(const std::vector<char>& header, std::vector<char>& in,
                            std::vector<char>& out, std::uint64_t chunk_pos) {
  out.clear();  // nothing to walk unless decompressed below
  const std::string compression = headerField(header, "compression");
  const std::string size_field = headerField(header, "size");
  if (compression == "none") {
    out.swap(in);
    return "";
  }
  if (size_field.size() != 4) return "";  // rosbag reports a malformed chunk header itself
  unsigned int size = le32(size_field.data());
  // lz4 and bz2 expand at most ~255x and ~100x: a larger claim is a corrupt field.
  if (size > 256ull * in.size() + 1024) {
    return "it is corrupt: the chunk at byte " + std::to_string(chunk_pos) + " claims " +
           std::to_string(size) + " bytes decompressed from " + std::to_string(in.size());
  }
  out.resize(size);
  int rc = 0;
  if (compression == "lz4") {
    rc = roslz4_buffToBuffDecompress(in.data(), static_cast<unsigned int>(in.size()),
                                     out.data(), &size) == ROSLZ4_OK ? 0 : 1;
  } else if (compression == "bz2") {
    rc = BZ2_bzBuffToBuffDecompress(out.data(), &size, in.data(),
                                    static_cast<unsigned int>(in.size()), 0, 0) == BZ_OK ? 0 : 1;
  } else {
    return "";  // an unknown compression: rosbag says so
  }
  // A chunk that does not decompress is rosbag's to report (the runner keeps the frames
  // before it); only a decompressed one is walked.
  out.resize(rc == 0 ? size : 0);
  return "";
}

// An index data record (op 0x04, version 1: <time 8 bytes><offset 4 bytes> per message)
// points into the chunk before it; rosbag reads a message header at each offset without
// checking it (a wild read on a corrupt one, found by pdt_fuzz_bag_input). Every offset must
// be the start of one of that chunk's records.
std::string checkIndexOffsets(const std::vector<char>& data, std::uint64_t index_pos,
                              const std::vector<std::uint32_t>& chunk_starts) {
  const auto at = "it is corrupt: the index record at byte " + std::to_string(index_pos);
  if (data.size() % 12 != 0) return at + " is not a whole number of entries";
  for (std::size_t e = 0; e < data.size(); e += 12) {
    const std::uint32_t offset = le32(&data[e + 8]);
    if (!std::binary_search(chunk_starts.begin(), chunk_starts.end(), offset)) {
      return at + " points at offset " + std::to_string(offset) +
             " of its chunk, where no record starts";
    }
  }
  return "";
}

}  // namespace

std::string checkBagRecords(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) return "";  // rosbag's own error says it
  const auto size = static_cast<std::uint64_t>(f.tellg());
  std::uint64_t pos = kMagicLen;
  char len_bytes[4];
  std::vector<char> header, data, plain;
  std::vector<std::uint32_t> chunk_starts;
  bool chunk_walked = false;  // the last chunk was decompressed and its records walked
  // Every record is <header_len><header><data_len><data>; neither length may run past the
  // end of the file (rosbag would allocate what a corrupt length says: gigabytes).
  while (pos < size) {
    const std::uint64_t record = pos;
    for (int part = 0; part < 2; ++part) {
      f.seekg(static_cast<std::streamoff>(pos));
      if (size - pos < 4 || !f.read(len_bytes, 4)) {
        return "it is corrupt: the record at byte " + std::to_string(pos) +
               " is cut off at the end of the file (" + std::to_string(size) + " bytes)";
      }
      const std::uint64_t len = le32(len_bytes);
      pos += 4;
      if (len > size - pos) {
        return "it is corrupt: the record at byte " + std::to_string(pos - 4) + " claims " +
               std::to_string(len) + " bytes of " + (part == 0 ? "header" : "data") +
               ", past the end of the file (" + std::to_string(size) + " bytes)";
      }
      std::vector<char>& buf = part == 0 ? header : data;
      const bool chunk = part == 1 && headerField(header, "op") == std::string(1, '\x05');
      const bool connection = part == 1 && isConnection(header.data(), header.size());
      const bool index =
          part == 1 && chunk_walked && headerField(header, "op") == std::string(1, '\x04') &&
          headerField(header, "ver") == std::string("\x01\x00\x00\x00", 4);
      if (part == 0 || chunk || connection || index) {
        buf.resize(len);
        if (!f.read(buf.data(), static_cast<std::streamsize>(len))) return "";
      }
      if (part == 0 || connection) {
        if (std::string why = checkHeaderFields(buf.data(), buf.size()); !why.empty()) {
          return "it is corrupt: the record at byte " + std::to_string(record) + " " + why;
        }
      }
      if (chunk) {
        if (std::string why = decompressChunk(header, data, plain, record); !why.empty()) {
          return why;
        }
        if (std::string why = checkChunkRecords(plain, record, chunk_starts); !why.empty()) {
          return why;
        }
        chunk_walked = !plain.empty() || data.empty();
      }
      if (index) {
        if (std::string why = checkIndexOffsets(data, record, chunk_starts); !why.empty()) {
          return why;
        }
      }
      pos += len;
    }
  }
  return "";
}

std::string diagnoseUnopenableBag(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) return "no such file, or it cannot be read";
  const auto size = static_cast<std::uint64_t>(f.tellg());
  f.seekg(0);
  char magic[kMagicLen];
  if (size < kMagicLen || !f.read(magic, kMagicLen) ||
      std::memcmp(magic, kMagic, kMagicLen) != 0) {
    return "not a ROS 1 bag of format 2.0 (" + std::to_string(size) + " bytes)";
  }
  const std::string repair = "`rosbag reindex " + path +
                             "` rebuilds the index from the chunks that are complete (it "
                             "keeps the original as .orig.bag); then run again";
  std::uint64_t index_pos = 0;
  if (!readIndexPos(f, index_pos)) return "its header record is damaged";
  if (index_pos == 0) return "it has no index: the recording never closed; " + repair;
  if (index_pos > size) {  // == size: an empty bag, no index records
    return "it is cut short: " + std::to_string(size) + " bytes, its index was to start at " +
           std::to_string(index_pos) + "; " + repair;
  }
  return "";
}

}  // namespace pdt
