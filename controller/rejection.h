#pragma once

namespace neurodmc::controller {

/// Why a measurement (or a clocked tick) was not used. Such a sample never reaches the DMC
/// or the learner; the MVs are held.
enum class Rejection {
  kNone,
  kWrongLength,  ///< not one value per CV (or per disturbance)
  kNonFinite,    ///< a NaN or an infinity
  kDuplicate,    ///< a sequence number already used
  kOutOfOrder,   ///< a sequence number older than the last one used
  kSuperseded,   ///< a newer measurement came before this one's disturbance
  kMissing,      ///< clocked: no measurement (or disturbance) has come yet
  kStale,        ///< clocked: the newest measurement or disturbance is older than its limit
  kNoReadback,   ///< the operating point's MVs are to be captured, and no readback came
  kOutOfRange,   ///< a reading outside its valid range (ValidRanges)
};

/// The reason in words, for the log ("duplicate sequence number").
const char* ToString(Rejection rejection);

}  // namespace neurodmc::controller
