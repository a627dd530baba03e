#pragma once
/// \file
/// PairWriter<CameraWriter>: the stereo part shared by the DSEC, MVSEC and RPG writers. It holds
/// one CameraWriter per camera (created by the derived constructor) and implements the
/// StereoEventWriter protocol once:
///   Append  InternalError "<what>: Append after Close" once closed, else left then right
///           (CameraWriter::Append(const EventArray&) validates and buffers/writes one camera).
///   Close   a no-op once closed; else marks closed, CameraWriter::Finish() left then right (flush
///           what is buffered), then the derived Complete() writes the remaining files
///           (calibration, ...) and commits the temporaries to their final names.

#include <memory>
#include <string>
#include <utility>

#include "the_sean/events/writers.hpp"
#include "the_sean/util/error.hpp"

namespace the_sean::internal {

template <class CameraWriter>
class PairWriter : public StereoEventWriter {
 public:
  void Append(const StereoEvents& events) final {
    TSB_ENSURE(!closed_, InternalError, "{}: Append after Close", what_);
    left_->Append(events.left);
    right_->Append(events.right);
  }

  void Close() final {
    if (closed_) return;
    closed_ = true;
    left_->Finish();
    right_->Finish();
    Complete();
  }

 protected:
  /// `what` names the writer in the Append-after-Close error (its folder or file).
  explicit PairWriter(std::string what) : what_(std::move(what)) {}
  /// Called once by Close after both cameras finished.
  virtual void Complete() = 0;

  std::unique_ptr<CameraWriter> left_, right_;

 private:
  std::string what_;
  bool closed_ = false;
};

}  // namespace the_sean::internal
