#include "tools/monitor/terminal_view.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "idl/cv_states.h"
#include "idl/learning_warnings.h"

namespace neurodmc::monitor {

namespace {

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%12.5g", v);
  return buffer;
}

std::string Padded(const std::string& text, std::size_t width) {
  return text.size() >= width ? text : text + std::string(width - text.size(), ' ');
}

std::string NameOf(const std::vector<std::string>& names, Eigen::Index i, const char* prefix) {
  return static_cast<std::size_t>(i) < names.size() ? names[static_cast<std::size_t>(i)]
                                                    : prefix + std::to_string(i + 1);
}

// The i-th value, or a dash when the vector is too short.
std::string Cell(const Eigen::VectorXd& v, Eigen::Index i) {
  return i < v.size() ? Number(v(i)) : std::string(11, ' ') + "-";
}

std::string Vector(const Eigen::VectorXd& v) {
  std::ostringstream out;
  out << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%s%.4g", i ? ", " : "", v(i));
    out << buffer;
  }
  out << "]";
  return out.str();
}

// One line per learning warning in force, e.g. "  WARN output at bound: reflux".
void RenderWarnings(std::ostringstream& out, const LatestValues& v, const ViewContext& context) {
  for (const dds::LearningWarningName& w : dds::kLearningWarningNames) {
    if ((v.learning_warnings & w.bit) == 0) continue;
    out << "  WARN " << w.label;
    if (w.bit == dds::kOutputAtBoundWarning) {
      std::string mvs;
      for (std::size_t j = 0; j < v.network_output_at_bound.size(); ++j) {
        if (!v.network_output_at_bound[j]) continue;
        mvs += (mvs.empty() ? "" : ", ") +
               NameOf(context.names.inputs, static_cast<Eigen::Index>(j), "u");
      }
      if (!mvs.empty()) out << ": " << mvs;
      out << " (the network's output sits at its bound: output_scale too small)";
    } else if (w.bit == dds::kLearningWorsensWarning) {
      out << " (tracking worse than at the start of learning)";
    }
    out << "\n";
  }
}

void RenderLoop(std::ostringstream& out, const LoopSnapshot& loop, const ViewContext& context) {
  const LoopCounters& n = loop.counters;
  const LatestValues& v = loop.latest;
  out << "loop '" << loop.loop_id << "'";
  if (v.sequence_number) {
    out << "  sample " << *v.sequence_number << "  t = " << v.sample_time;
    if (!context.time_unit.empty()) out << " " << context.time_unit;
  }
  if (v.have_status) {
    out << "  " << (v.auto_mode ? "AUTO" : "MANUAL") << "  learning "
        << (v.learning ? (v.learning_paused ? "PAUSED (rolled back)" : "on") : "off")
        << "  readback " << (v.readback ? "yes" : "none");
    if (v.drive_term > 0) {
      out << "  DRIVEN BY STANDBY since sample " << v.took_over_at << " (term " << v.drive_term
          << ")";
    } else {
      out << "  driven by the primary";
    }
  }
  if (loop.run_ended) out << "  the plant ended its run";
  if (loop.controllers > 1) out << "  " << loop.controllers << " CONTROLLERS ON THIS LOOP";
  out << "\n";
  out << "  samples " << n.samples;
  if (context.target_samples > 0) out << "/" << context.target_samples;
  if (n.measurements != n.samples) out << " (" << n.measurements << " measurements)";
  out << "   statuses " << n.statuses << "   actions " << n.control_actions << "   rejected "
      << n.rejected << "   late " << n.late << "   not accepted " << n.not_accepted;
  if (n.invalid_measurements > 0) out << "   invalid " << n.invalid_measurements;
  if (n.stale > 0) out << "   stale " << n.stale;
  out << "   pending " << loop.pending << "\n";
  // What the plant did to the controls, and what the limits and the supervisor did.
  out << "  held " << n.held << "   overridden " << n.overridden << "   constrained "
      << n.constrained << "   qp failures " << n.qp_failures << "   guarded " << n.guarded
      << "   rollbacks " << n.rollbacks;
  if (v.bad_reads > 0) out << "   bad CV reads " << v.bad_reads;
  out << "\n";
  RenderWarnings(out, v, context);
  if (v.network_output_scale.size() > 0) {
    out << "  network scales: output " << Vector(v.network_output_scale)
        << " per unit of tanh, input " << Vector(v.network_input_scale) << "\n";
  }

  out << "  " << Padded("CV", 14) << Padded("           y", 13) << Padded("           r", 13)
      << "       r - y  state\n";
  const Eigen::Index ny = std::max(v.y.size(), v.r.size());
  for (Eigen::Index i = 0; i < ny; ++i) {
    const bool both = i < v.y.size() && i < v.r.size();
    out << "  " << Padded(NameOf(context.names.outputs, i, "y"), 14) << Cell(v.y, i) << " "
        << Cell(v.r, i) << " " << (both ? Number(v.r(i) - v.y(i)) : std::string(11, ' ') + "-")
        << "  " << dds::CvStateName(v.cv_state, static_cast<std::size_t>(i)) << "\n";
  }
  out << "  " << Padded("MV", 14) << Padded("           U", 13) << Padded("   U_c (DMC)", 13)
      << Padded("  U_n (net)", 13) << "      |ΔU_d|\n";
  const Eigen::Index nu = std::max(v.u.size(), v.delta_u_disturbance.size());
  for (Eigen::Index i = 0; i < nu; ++i) {
    out << "  " << Padded(NameOf(context.names.inputs, i, "u"), 14) << Cell(v.u, i) << " "
        << Cell(v.u_dmc, i) << " " << Cell(v.u_network, i) << " "
        << (i < v.delta_u_disturbance.size() ? Number(std::abs(v.delta_u_disturbance(i)))
                                             : std::string(11, ' ') + "-")
        << "\n";
  }
  out << "  ISE per cycle (" << loop.cycles << " complete)";
  if (loop.recent_cycles.empty()) out << ": none yet";
  out << "\n";
  for (const CycleResult& c : loop.recent_cycles) {
    out << "    cycle " << c.cycle << ": " << Vector(c.stats.ise) << "  total "
        << Number(c.stats.Total()) << "\n";
  }
}

}  // namespace

std::string RenderScreen(const MonitorSnapshot& snapshot, const ViewContext& context) {
  std::ostringstream out;
  char elapsed[32];
  std::snprintf(elapsed, sizeof elapsed, "%.1f", context.elapsed_seconds);
  out << "neurodmc-monitor   domain " << context.domain << "   " << elapsed << " s   db "
      << context.db << " (" << snapshot.written << "/" << snapshot.logged << " rows written)\n";
  if (snapshot.loops.empty()) out << "waiting for samples...\n";
  for (const LoopSnapshot& loop : snapshot.loops) {
    out << "\n";
    RenderLoop(out, loop, context);
  }
  return out.str();
}

std::string RenderProgressLine(const MonitorSnapshot& snapshot, const ViewContext& context) {
  std::ostringstream out;
  char elapsed[32];
  std::snprintf(elapsed, sizeof elapsed, "%.1f", context.elapsed_seconds);
  out << "[" << elapsed << " s] ";
  if (snapshot.loops.empty()) out << "waiting for samples; ";
  for (const LoopSnapshot& loop : snapshot.loops) {
    const LoopCounters& n = loop.counters;
    out << loop.loop_id << ": " << n.samples;
    if (context.target_samples > 0) {
      out << "/" << context.target_samples << " (" << (100 * n.samples / context.target_samples)
          << "%)";
    }
    out << " samples, " << loop.cycles << " cycles";
    if (loop.run_ended) out << ", run ended";
    if (loop.controllers > 1) out << ", " << loop.controllers << " CONTROLLERS";
    if (loop.latest.drive_term > 0) {
      out << ", standby drives since sample " << loop.latest.took_over_at;
    }
    if (!loop.recent_cycles.empty()) {
      out << ", last ISE " << Vector(loop.recent_cycles.back().stats.ise);
    }
    out << ", rejected " << n.rejected << ", late " << n.late << ", held " << n.held
        << ", overridden " << n.overridden;
    for (const dds::LearningWarningName& w : dds::kLearningWarningNames) {
      if ((loop.latest.learning_warnings & w.bit) != 0) out << ", WARN " << w.label;
    }
    out << "; ";
  }
  out << snapshot.written << " rows written";
  return out.str();
}

std::string InPlace(const std::string& screen) {
  std::string out = "\x1b[H";
  std::size_t start = 0;
  while (start < screen.size()) {
    const std::size_t end = screen.find('\n', start);
    const std::size_t stop = end == std::string::npos ? screen.size() : end;
    out.append(screen, start, stop - start);
    out += "\x1b[K\n";
    start = stop + 1;
  }
  return out + "\x1b[J";
}

bool ProgressPacer::Due(std::uint64_t samples, double elapsed_seconds) {
  bool due = elapsed_seconds - last_time_ >= period_;
  if (target_ > 0) {
    const int decile = static_cast<int>(std::min<std::uint64_t>(10, 10 * samples / target_));
    if (decile > last_decile_) {
      last_decile_ = decile;
      due = true;
    }
  }
  if (due) last_time_ = elapsed_seconds;
  return due;
}

}  // namespace neurodmc::monitor
