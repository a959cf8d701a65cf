#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

namespace neurodmc::plant {

/// The control a plant holds (zero-order hold) between the controls it receives: the
/// absolute u in force, the newest sequence number answered, and the count of what was
/// refused. One rule for every plant-side process (Fast DDS, Cyclone, the benchmark):
/// - a control of the wrong length or with a NaN or an infinity is malformed: counted,
///   never held, and it answers nothing;
/// - a control older than the newest held one was overtaken: dropped;
/// - a repeat (the same sequence number again, e.g. the answer to a re-offered sample) is
///   dropped too: the first answer to a sample is the one the plant applied, and what a
///   DMC's readback must see (counted in repeats()).
/// Not thread-safe: see ControlMailbox for a listener that puts from another thread.
class ControlHold {
 public:
  /// What Put did with a control.
  enum class Verdict { kHeld, kRepeat, kOvertaken, kMalformed };

  /// @p initial: the absolute MVs held until the first control comes; its length is the
  /// length every control must have.
  explicit ControlHold(Eigen::VectorXd initial);

  /// Offers the control answering sample @p sequence_number.
  /// Real-time safe: allocates nothing, throws nothing.
  Verdict Put(std::uint64_t sequence_number, const Eigen::Ref<const Eigen::VectorXd>& u);

  /// Whether the held control answers sample @p sequence_number (it answers it or a later one).
  bool Answers(std::uint64_t sequence_number) const {
    return newest_ && *newest_ >= sequence_number;
  }
  /// The absolute u in force.
  const Eigen::VectorXd& u() const { return u_; }
  /// The sequence number of the held control; none before the first.
  std::optional<std::uint64_t> newest() const { return newest_; }
  long malformed() const { return malformed_; }
  long repeats() const { return repeats_; }
  long overtaken() const { return overtaken_; }

 private:
  Eigen::VectorXd u_;
  std::optional<std::uint64_t> newest_;
  long malformed_ = 0;
  long repeats_ = 0;
  long overtaken_ = 0;
};

}  // namespace neurodmc::plant
