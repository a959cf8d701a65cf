#include "tools/monitor/loop_view.h"

#include <cmath>

#include "idl/wire_vector.h"

namespace neurodmc::monitor {

namespace {

bool AllFinite(const std::vector<double>& values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

bool Valid(const std::vector<double>& values, int size) {
  return static_cast<int>(values.size()) == size && AllFinite(values);
}

bool Passed(const std::optional<std::uint64_t>& max_seen, std::uint64_t k) {
  return max_seen && *max_seen > k;
}

void Raise(std::optional<std::uint64_t>& max_seen, std::uint64_t k) {
  if (!max_seen || k > *max_seen) max_seen = k;
}

// The wire vector, or an empty one when it has not the expected size.
Eigen::VectorXd Sized(const std::vector<double>& values, int size) {
  if (static_cast<int>(values.size()) != size) return {};
  return dds::FromWire(values);
}

}  // namespace

void LoopView::RestartingCounter::Update(std::uint64_t value) {
  if (value < current) before_restarts += current;
  current = value;
}

LoopView::LoopView(LoopShape shape, JoinedSink on_joined, CycleSink on_cycle)
    : shape_((shape.Check(), shape)),
      on_joined_(std::move(on_joined)),
      on_cycle_(std::move(on_cycle)),
      accumulator_(shape.num_outputs, shape.num_inputs, shape.sample_time) {}

LoopView::Row* LoopView::RowFor(std::uint64_t k) {
  if (last_emitted_ && k <= *last_emitted_) {
    ++counters_.stale;
    return nullptr;
  }
  auto [it, inserted] = rows_.try_emplace(k);
  if (inserted) it->second.set_point_topic = set_point_topic_;
  return &it->second;
}

void LoopView::Add(const neurodmc::Measurement& m) {
  ++counters_.measurements;
  const std::uint64_t k = m.sequence_number();
  if (!max_any_measurement_ || k > *max_any_measurement_) {
    max_any_measurement_ = k;
    ++counters_.samples;
  }
  if (static_cast<int>(m.values().size()) != shape_.num_outputs) {
    ++counters_.invalid_measurements;
    return;
  }
  // A CV that reads NaN or infinity (a bad reading: the controller may predict it) leaves
  // the others worth showing: the sample is joined, that CV empty and the sample out of the
  // ISE, unless a finite measurement of the same sample comes.
  const bool finite = AllFinite(m.values());
  if (!finite) ++counters_.invalid_measurements;
  if (!latest_.sequence_number || k >= *latest_.sequence_number) {
    latest_.sequence_number = k;
    latest_.sample_time = m.sample_time();
    latest_.y = dds::FromWire(m.values());
  }
  Raise(max_measurement_, k);
  if (Row* row = RowFor(k);
      row != nullptr && (!row->measurement || (finite && !AllFinite(row->measurement->values())))) {
    row->measurement = m;
  }
  Drain(false);
}

void LoopView::Add(const neurodmc::Disturbance& d) {
  ++counters_.disturbances;
  const std::uint64_t k = d.sequence_number();
  if (Valid(d.values(), shape_.num_disturbances)) {
    Raise(max_disturbance_, k);
    if (Row* row = RowFor(k); row != nullptr && !row->disturbance) row->disturbance = d;
  }
  Drain(false);
}

void LoopView::Add(const neurodmc::SetPoint& p) {
  ++counters_.set_points;
  set_point_topic_ = dds::FromWire(p.values());
  if (!latest_.have_status) latest_.r = set_point_topic_;
}

void LoopView::Add(const neurodmc::ControlAction& c) {
  ++counters_.control_actions;
  const std::uint64_t k = c.sequence_number();
  latest_.u = dds::FromWire(c.u());
  latest_.u_dmc = dds::FromWire(c.u_dmc());
  latest_.u_network = dds::FromWire(c.u_network());
  Raise(max_control_, k);
  if (Row* row = RowFor(k); row != nullptr && !row->control) row->control = c;
  Drain(false);
}

void LoopView::Add(const neurodmc::ControllerStatus& s) {
  ++counters_.statuses;
  const std::uint64_t k = s.sequence_number();
  if (!s.accepted()) ++counters_.not_accepted;
  rejected_.Update(s.rejected());
  late_.Update(s.late());
  held_.Update(s.held());
  overridden_.Update(s.overridden());
  constrained_.Update(s.constrained());
  qp_failures_.Update(s.qp_failures());
  guarded_.Update(s.guarded());
  rollbacks_.Update(s.rollbacks());
  counters_.rejected = rejected_.total();
  counters_.late = late_.total();
  counters_.held = held_.total();
  counters_.overridden = overridden_.total();
  counters_.constrained = constrained_.total();
  counters_.qp_failures = qp_failures_.total();
  counters_.guarded = guarded_.total();
  counters_.rollbacks = rollbacks_.total();
  latest_.learning_paused = s.learning_paused();
  latest_.learning_warnings = s.learning_warnings();
  latest_.network_output_at_bound = s.network_output_at_bound();
  latest_.network_output_scale = dds::FromWire(s.network_output_scale());
  latest_.network_input_scale = dds::FromWire(s.network_input_scale());
  latest_.readback = s.readback();
  latest_.cv_state = s.cv_state();
  latest_.bad_reads = s.bad_reads();
  latest_.drive_term = s.drive_term();
  latest_.took_over_at = s.took_over_at();
  latest_.have_status = true;
  latest_.r = dds::FromWire(s.setpoint());
  latest_.delta_u_disturbance = dds::FromWire(s.delta_u_disturbance());
  latest_.learning = s.learning();
  latest_.auto_mode = s.auto_mode();
  // Only accepted statuses tell that the controller moved past k: after a rejected one for
  // a later number, the accepted one for k may still come.
  if (s.accepted()) Raise(max_status_, k);
  if (Row* row = RowFor(k); row != nullptr) {
    if (!row->status || (!row->status->accepted() && s.accepted())) row->status = s;
  }
  Drain(false);
}

void LoopView::Finish() { Drain(true); }

void LoopView::CountWarnings(const neurodmc::ControllerStatus& s) {
  const std::uint32_t bits = s.learning_warnings();
  for (std::size_t i = 0; i < std::size(dds::kLearningWarningNames); ++i) {
    if ((bits & dds::kLearningWarningNames[i].bit) != 0) ++counters_.warning_samples[i];
  }
  if ((bits & dds::kOutputAtBoundWarning) == 0) return;
  std::vector<bool>& mvs = counters_.output_at_bound_mvs;
  const std::vector<bool>& at_bound = s.network_output_at_bound();
  if (mvs.size() < at_bound.size()) mvs.resize(at_bound.size(), false);
  for (std::size_t j = 0; j < at_bound.size(); ++j) mvs[j] = mvs[j] || at_bound[j];
}

bool LoopView::JoinedThrough(std::uint64_t sequence_number) const {
  return rows_.empty() || rows_.begin()->first > sequence_number;
}

bool LoopView::IsFinal(std::uint64_t k, const Row& row) const {
  const bool measurement = row.measurement || Passed(max_measurement_, k);
  const bool status = (row.status && row.status->accepted()) || Passed(max_status_, k);
  const bool control = row.control || Passed(max_control_, k);
  const bool disturbance =
      shape_.num_disturbances == 0 || row.disturbance || Passed(max_disturbance_, k);
  return measurement && status && control && disturbance;
}

void LoopView::Drain(bool finishing) {
  while (!rows_.empty()) {
    auto it = rows_.begin();
    if (!finishing && rows_.size() <= kMaxPending && !IsFinal(it->first, it->second)) break;
    Emit(it->first, it->second);
    last_emitted_ = it->first;
    rows_.erase(it);
  }
}

void LoopView::Emit(std::uint64_t k, const Row& row) {
  const int ny = shape_.num_outputs;
  const int nu = shape_.num_inputs;
  const auto n = static_cast<std::uint64_t>(shape_.cycle_samples);
  const bool in_ise = row.measurement && AllFinite(row.measurement->values()) && row.status &&
                      static_cast<int>(row.status->setpoint().size()) == ny &&
                      static_cast<int>(row.status->delta_u_disturbance().size()) == nu;

  const std::uint64_t cycle = k / n;
  if (accumulating_cycle_ != cycle) {
    accumulator_.Reset();
    accumulating_cycle_ = cycle;
  }
  if (in_ise) {
    accumulator_.Add(dds::FromWire(row.measurement->values()),
                     dds::FromWire(row.status->setpoint()),
                     dds::FromWire(row.status->delta_u_disturbance()));
    ++counters_.in_ise;
  }
  ++counters_.joined;
  if (row.status) CountWarnings(*row.status);

  if (on_joined_) {
    JoinedSample s;
    s.sequence_number = k;
    s.sample_time = row.measurement ? row.measurement->sample_time()
                    : row.status    ? row.status->sample_time()
                    : row.control   ? row.control->sample_time()
                                    : std::nan("");
    s.has_measurement = row.measurement.has_value();
    s.has_status = row.status.has_value();
    s.accepted = row.status && row.status->accepted();
    s.in_ise = in_ise;
    if (row.measurement) s.y = dds::FromWire(row.measurement->values());
    if (row.disturbance) s.d = dds::FromWire(row.disturbance->values());
    if (row.control) {
      s.u = Sized(row.control->u(), nu);
      s.u_dmc = Sized(row.control->u_dmc(), nu);
      s.u_network = Sized(row.control->u_network(), nu);
    }
    if (row.status) {
      s.r = Sized(row.status->setpoint(), ny);
      s.delta_u_model = Sized(row.status->delta_u_model(), nu);
      s.delta_u_disturbance = Sized(row.status->delta_u_disturbance(), nu);
      s.disturbance_estimate = Sized(row.status->disturbance_estimate(), ny);
      const std::vector<std::uint8_t>& states = row.status->cv_state();
      s.cv_state = Sized(std::vector<double>(states.begin(), states.end()), ny);
    } else {
      s.r = static_cast<int>(row.set_point_topic.size()) == ny ? row.set_point_topic
                                                               : Eigen::VectorXd();
    }
    on_joined_(s);
  }

  if (k % n == n - 1 && accumulator_.samples() == shape_.cycle_samples) {
    CycleResult result{cycle + 1, cycle * n, accumulator_.Stats()};
    cycles_.push_back(result);
    if (on_cycle_) on_cycle_(result);
  }
}

}  // namespace neurodmc::monitor
