#include "bag_file_check.h"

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

// The bag header record's index_pos field (format 2.0: a header of len-prefixed
// "name=value" fields right after the version line), or false when it cannot be read.
bool readIndexPos(std::ifstream& f, std::uint64_t& index_pos) {
  char len_bytes[4];
  if (!f.read(len_bytes, 4)) return false;
  const std::uint32_t len = le32(len_bytes);
  if (len == 0 || len > 4096) return false;
  std::vector<char> header(len);
  if (!f.read(header.data(), len)) return false;
  for (std::size_t pos = 0; pos + 4 <= len;) {
    const std::uint32_t field = le32(&header[pos]);
    if (field > len - pos - 4) return false;
    const char* name = &header[pos + 4];
    if (field == 18 && std::memcmp(name, "index_pos=", 10) == 0) {
      index_pos = le64(name + 10);
      return true;
    }
    pos += 4 + field;
  }
  return false;
}

}  // namespace

std::string checkBagRecords(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) return "";  // rosbag's own error says it
  const auto size = static_cast<std::uint64_t>(f.tellg());
  std::uint64_t pos = kMagicLen;
  char len_bytes[4];
  // Every record is <header_len><header><data_len><data>; neither length may run past the
  // end of the file (rosbag would allocate what a corrupt length says: gigabytes).
  while (pos < size) {
    for (const char* part : {"header", "data"}) {
      f.seekg(static_cast<std::streamoff>(pos));
      if (size - pos < 4 || !f.read(len_bytes, 4)) {
        return "it is corrupt: the record at byte " + std::to_string(pos) +
               " is cut off at the end of the file (" + std::to_string(size) + " bytes)";
      }
      const std::uint64_t len = le32(len_bytes);
      pos += 4;
      if (len > size - pos) {
        return "it is corrupt: the record at byte " + std::to_string(pos - 4) + " claims " +
               std::to_string(len) + " bytes of " + part + ", past the end of the file (" +
               std::to_string(size) + " bytes)";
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
