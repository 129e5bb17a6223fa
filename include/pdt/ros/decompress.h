// Decoding of sensor_msgs/CompressedImage as image_transport's compressed and
// compressedDepth plugins write it. Debian 12 packages neither plugin, so pdt decodes them
// itself: the pdt/Decompress nodelet in the graph and the offline runner on bags.
#pragma once

#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

namespace pdt {

// True for compressedDepth ("16UC1; compressedDepth png", "32FC1; compressedDepth"), false
// for colour ("bgr8; jpeg compressed bgr8", "png", ...).
bool isCompressedDepth(const sensor_msgs::CompressedImage& msg);

// Colour (jpeg / png) -> bgr8 (mono images become bgr8 too). The header is kept.
// Throws std::invalid_argument when the data does not decode.
sensor_msgs::ImagePtr decompressColour(const sensor_msgs::CompressedImage& msg);

// compressedDepth -> 16UC1 millimetres or 32FC1 metres (NaN where no depth), as encoded:
// a 12-byte header (format, inverse-depth quantisation A and B) and a 16-bit PNG; 32FC1
// depth was stored as A / (depth) + B. Throws std::invalid_argument on a short or
// undecodable payload or an encoding other than 16UC1 / 32FC1.
sensor_msgs::ImagePtr decompressDepth(const sensor_msgs::CompressedImage& msg);

// Either of the above by the format string.
sensor_msgs::ImagePtr decompress(const sensor_msgs::CompressedImage& msg);

}  // namespace pdt
