// Pairs a stage's own frame (depth + blobs, which pdt stamps identically, so they are
// synchronised exactly upstream) with the camera driver's colour image, whose stamp can
// differ from the depth's by a few tens of ms on real drivers (openni2 and freenect run
// the two streams unsynchronised). A frame is paired with the colour image nearest in time
// within `max_offset`, once no nearer one can still come: a colour image at or after the
// frame's stamp has arrived. Frames that cannot be paired are dropped with a reason.
#pragma once

#include <ros/time.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <functional>
#include <utility>

namespace pdt {

template <typename Frame, typename Colour>
class StampPairer {
 public:
  // `stamp_of_*`: the message's stamp. `max_offset`: seconds. `depth`: frames and colour
  // images kept waiting (a driver's colour stream running late by more is dropped).
  StampPairer(std::function<ros::Time(const Frame&)> stamp_of_frame,
              std::function<ros::Time(const Colour&)> stamp_of_colour, double max_offset,
              std::size_t depth = 5)
      : frame_stamp_(std::move(stamp_of_frame)),
        colour_stamp_(std::move(stamp_of_colour)),
        max_offset_(max_offset),
        depth_(depth) {}

  // kNoColourInTime: the nearest colour image is more than max_offset away; kColourLate:
  // `depth` frames waited and no colour image at or after the oldest arrived.
  enum class Drop { kNoColourInTime, kColourLate };
  using OnPair = std::function<void(const Frame&, const Colour&)>;
  using OnDrop = std::function<void(const Frame&, Drop)>;

  void addFrame(Frame f, const OnPair& pair, const OnDrop& drop) {
    // A stream that jumped back (a looping bag): the colour images from before the jump
    // (stamped near the previous frame, not this one) go; any from after it stay.
    const ros::Time t = frame_stamp_(f);
    if (has_last_frame_ && t < last_frame_) {
      const ros::Time before = last_frame_;
      const double slack = max_offset_;
      colours_.erase(std::remove_if(colours_.begin(), colours_.end(),
                                    [&](const Colour& c) {
                                      const ros::Time s = colour_stamp_(c);
                                      return (s - t).toSec() > slack &&
                                             (before - s).toSec() <= slack;
                                    }),
                     colours_.end());
    }
    last_frame_ = t;
    has_last_frame_ = true;
    frames_.push_back(std::move(f));
    if (frames_.size() > depth_) {
      drop(frames_.front(), Drop::kColourLate);
      frames_.pop_front();
    }
    flush(pair, drop);
  }

  void addColour(Colour c, const OnPair& pair, const OnDrop& drop) {
    // A stream that jumped back (a looping bag) starts over.
    if (!colours_.empty() && colour_stamp_(c) < colour_stamp_(colours_.back())) colours_.clear();
    colours_.push_back(std::move(c));
    if (colours_.size() > 2 * depth_) colours_.pop_front();
    flush(pair, drop);
  }

  double maxOffset() const { return max_offset_; }

 private:
  // Pairs or drops the oldest frames while that can be decided.
  void flush(const OnPair& pair, const OnDrop& drop) {
    while (!frames_.empty() && !colours_.empty()) {
      const ros::Time t = frame_stamp_(frames_.front());
      // Colour images arrive in stamp order: until one at or after t is here, a nearer one
      // may still come.
      if (colour_stamp_(colours_.back()) < t) return;
      const Colour* best = nullptr;
      double best_dt = 0.0;
      for (const Colour& c : colours_) {
        const double dt = std::abs((colour_stamp_(c) - t).toSec());
        if (best == nullptr || dt < best_dt) {
          best = &c;
          best_dt = dt;
        }
      }
      if (best_dt <= max_offset_) {
        pair(frames_.front(), *best);
      } else {
        drop(frames_.front(), Drop::kNoColourInTime);
      }
      frames_.pop_front();
    }
  }

  std::function<ros::Time(const Frame&)> frame_stamp_;
  std::function<ros::Time(const Colour&)> colour_stamp_;
  double max_offset_;
  std::size_t depth_;
  std::deque<Frame> frames_;
  ros::Time last_frame_;
  bool has_last_frame_ = false;
  std::deque<Colour> colours_;
};

}  // namespace pdt
