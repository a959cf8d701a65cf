#include "controller/rejection.h"

namespace neurodmc::controller {

const char* ToString(Rejection rejection) {
  switch (rejection) {
    case Rejection::kNone:
      return "accepted";
    case Rejection::kWrongLength:
      return "wrong vector length";
    case Rejection::kNonFinite:
      return "NaN or infinity";
    case Rejection::kDuplicate:
      return "duplicate sequence number";
    case Rejection::kOutOfOrder:
      return "out-of-order sequence number";
    case Rejection::kSuperseded:
      return "superseded before its disturbance arrived";
    case Rejection::kMissing:
      return "no measurement or disturbance yet";
    case Rejection::kStale:
      return "measurement or disturbance older than its age limit";
    case Rejection::kOutOfRange:
      return "a reading outside its valid range";
    case Rejection::kNoReadback:
      return "no applied MVs to capture the operating point's inputs from";
  }
  return "unknown";
}

}  // namespace neurodmc::controller
