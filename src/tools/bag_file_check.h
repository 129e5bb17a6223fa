// What is wrong with a file rosbag refused to open, read from its first bytes: a user gets
// an action ("rosbag reindex X") rather than "wanted 4 bytes, read 0".
#pragma once

#include <string>

namespace pdt {

// Empty when the file looks like a sound ROS 1 bag (v2.0, index present and inside the
// file); else one of: no such file, not a ROS 1 v2.0 bag, no index (the recording never
// closed), cut short (the index lies past the end), each with what repairs it.
std::string diagnoseUnopenableBag(const std::string& path);

// Empty when every top-level record of the file (format 2.0) fits inside it, and every
// record inside every chunk (decompressed: none, lz4, bz2) fits inside its chunk with its
// header fields inside its header; else where the first one that does not is. Checked
// before rosbag opens a bag: rosbag allocates whatever a record's length says (gigabytes for
// a corrupt one) and parses a chunk's headers without bounds (a heap over-read).
std::string checkBagRecords(const std::string& path);

}  // namespace pdt
