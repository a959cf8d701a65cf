#include "tools/monitor/log_replay.h"

#include <type_traits>
#include <variant>

namespace neurodmc::monitor {

ReplayedLoop ReplayLoop(const SampleLogContents& contents, const LoopShape& shape,
                        const std::string& loop_id) {
  ReplayedLoop out;
  LoopView view(shape, [&](const JoinedSample& s) { out.joined.push_back(s); });
  for (const LogRecord& record : contents.records) {
    std::visit(
        [&](const auto& item) {
          using T = std::decay_t<decltype(item)>;
          if constexpr (!std::is_same_v<T, CycleRecord> && !std::is_same_v<T, MetaRecord>) {
            if (item.loop_id().to_string() == loop_id) view.Add(item);
          }
        },
        record.item);
  }
  view.Finish();
  out.cycles = view.cycles();
  out.counters = view.counters();
  out.latest = view.latest();
  return out;
}

}  // namespace neurodmc::monitor
