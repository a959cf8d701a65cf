// TypedWriter and TypedReader over real DDS: exact round trips of every type, the QoS the
// profiles promise (late joiners, deadlines, a dead writer noticed), and replies from a
// listener.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "tests/idl/test_support.h"
#include "tests/support/test_domain.h"
#include "tests/support/wait_until.h"

extern char** environ;

namespace neurodmc::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::Inbox;
using testing::MakeSample;

// Generous bounds: discovery on a loaded 2-core machine can take a while; a pass is fast.
constexpr seconds kMatchTimeout{10};
constexpr seconds kDeliveryTimeout{10};

template <class T>
class TypedEndpointTest : public ::testing::Test {};
using WireTypes =
    ::testing::Types<neurodmc::Measurement, neurodmc::Disturbance, neurodmc::ControlAction,
                     neurodmc::ControllerStatus, neurodmc::SetPoint, neurodmc::OperatorCommand>;
TYPED_TEST_SUITE(TypedEndpointTest, WireTypes);

// The loop ids one test writes: a few instances, and one of the longest id the wire allows.
std::vector<std::string> LoopIds(const std::string& name) {
  std::vector<std::string> ids;
  ids.reserve(5);
  for (int i = 0; i < 4; ++i)
    ids.push_back(neurodmc::testing::TestLoopId(name) + "-" + std::to_string(i));
  std::string longest = neurodmc::testing::TestLoopId(name) + "-";
  longest.resize(64, 'z');
  ids.push_back(longest);
  return ids;
}

TYPED_TEST(TypedEndpointTest, ListenerReceivesEverySampleExactly) {
  using T = TypeParam;
  Participant participant(neurodmc::testing::TestDomain());
  const std::vector<std::string> loops = LoopIds("listener");
  Inbox<T> inbox;
  ReaderOptions<T> options;
  options.on_sample = [&](const T& sample, const fdds::SampleInfo& info) {
    EXPECT_TRUE(info.valid_data);
    if (sample.loop_id().to_string().rfind(neurodmc::testing::TestLoopId("listener"), 0) == 0) {
      inbox.Push(sample);
    }
  };
  TypedReader<T> reader(participant, options);
  TypedWriter<T> writer(participant);
  EXPECT_EQ(writer.type_name(), TopicTraits<T>::kTypeName);
  EXPECT_EQ(reader.type_name(), TopicTraits<T>::kTypeName);
  EXPECT_EQ(writer.topic_name(), TopicTraits<T>::kTopic);
  ASSERT_TRUE(writer.WaitForMatch(kMatchTimeout));
  ASSERT_TRUE(reader.WaitForMatch(kMatchTimeout));
  EXPECT_GE(writer.matched_readers(), 1);
  EXPECT_GE(reader.matched_writers(), 1);

  std::map<std::string, T> sent;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const T sample = MakeSample<T>(loops[i], 100 + i);
    sent.emplace(loops[i], sample);
    ASSERT_TRUE(writer.Write(sample));
  }
  ASSERT_TRUE(inbox.WaitFor(loops.size(), kDeliveryTimeout));
  const std::vector<T> received = inbox.items();
  ASSERT_EQ(received.size(), loops.size());
  for (const T& sample : received) {
    const auto it = sent.find(sample.loop_id().to_string());
    ASSERT_NE(it, sent.end()) << sample.loop_id().to_string();
    EXPECT_EQ(sample, it->second) << sample.loop_id().to_string();
  }
}

TYPED_TEST(TypedEndpointTest, TakeLoopReceivesEverySampleExactly) {
  using T = TypeParam;
  Participant writer_side(neurodmc::testing::TestDomain());
  Participant reader_side(neurodmc::testing::TestDomain());  // a second participant, same process
  const std::vector<std::string> loops = LoopIds("take");
  TypedReader<T> reader(reader_side);
  TypedWriter<T> writer(writer_side);
  ASSERT_TRUE(writer.WaitForMatch(kMatchTimeout));
  std::map<std::string, T> sent;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const T sample = MakeSample<T>(loops[i], 200 + i);
    sent.emplace(loops[i], sample);
    ASSERT_TRUE(writer.Write(sample));
  }
  std::map<std::string, T> received;
  const auto end = std::chrono::steady_clock::now() + kDeliveryTimeout;
  while (received.size() < loops.size() && std::chrono::steady_clock::now() < end) {
    if (!reader.WaitForData(milliseconds(200))) continue;
    reader.Take([&](const T& sample, const fdds::SampleInfo&) {
      if (sent.count(sample.loop_id().to_string()) != 0) {
        received.emplace(sample.loop_id().to_string(), sample);
      }
    });
  }
  EXPECT_EQ(received, sent);
}

// idl/README.md: an endpoint holds up to 1024 loops, and every reader sees every loop of the
// domain. A thousand loops' samples all arrive (with the old limit of 64 instances, the
// writer refused the 65th loop's first write).
TYPED_TEST(TypedEndpointTest, AThousandLoopsShareOneWriterAndOneReader) {
  using T = TypeParam;
  Participant participant(neurodmc::testing::TestDomain());
  const std::string prefix = neurodmc::testing::TestLoopId("thousand") + "-";
  std::mutex mutex;
  std::set<std::string> second_heard;  // the loops whose second sample arrived whole
  std::condition_variable changed;
  ReaderOptions<T> options;
  options.on_sample = [&](const T& sample, const fdds::SampleInfo&) {
    const std::string id = sample.loop_id().to_string();
    if (id.rfind(prefix, 0) != 0 || !(sample == MakeSample<T>(id, 2))) return;
    std::lock_guard<std::mutex> lock(mutex);
    second_heard.insert(id);
    changed.notify_all();
  };
  TypedReader<T> reader(participant, options);
  TypedWriter<T> writer(participant);
  ASSERT_TRUE(writer.WaitForMatch(kMatchTimeout));
  constexpr int kLoops = 1000;
  for (std::uint64_t k = 1; k <= 2; ++k) {  // twice, so every instance exists when written
    for (int i = 0; i < kLoops; ++i) {
      ASSERT_TRUE(writer.Write(MakeSample<T>(prefix + std::to_string(i), k))) << i;
    }
  }
  std::unique_lock<std::mutex> lock(mutex);
  const bool all =
      changed.wait_for(lock, kDeliveryTimeout, [&] { return second_heard.size() == kLoops; });
  EXPECT_TRUE(all) << second_heard.size() << " of " << kLoops << " loops heard";
}

// The end of a run (idl/README.md): a disposed instance reaches the reader after the samples
// written before it, with its loop id, and only that instance ends.
TYPED_TEST(TypedEndpointTest, ADisposedInstanceEndsAfterItsSamplesWithItsLoopId) {
  using T = TypeParam;
  Participant participant(neurodmc::testing::TestDomain());
  const std::vector<std::string> loops = LoopIds("dispose");
  std::mutex mutex;
  std::vector<std::string> events;  // "sample <loop>" or "ended <loop> <how>", in order
  ReaderOptions<T> options;
  options.on_sample = [&](const T& sample, const fdds::SampleInfo&) {
    std::lock_guard<std::mutex> lock(mutex);
    events.push_back("sample " + sample.loop_id().to_string());
  };
  options.on_disposed = [&](const std::string& loop_id) {
    std::lock_guard<std::mutex> lock(mutex);
    events.push_back("ended " + loop_id + " disposed");
  };
  TypedReader<T> reader(participant, options);
  TypedWriter<T> writer(participant);
  ASSERT_TRUE(writer.WaitForMatch(kMatchTimeout));
  ASSERT_TRUE(reader.WaitForMatch(kMatchTimeout));
  ASSERT_TRUE(writer.Write(MakeSample<T>(loops[0], 1)));
  ASSERT_TRUE(writer.Write(MakeSample<T>(loops[1], 2)));
  ASSERT_TRUE(writer.Dispose(MakeSample<T>(loops[0], 0)));
  const std::vector<std::string> expected{"sample " + loops[0], "sample " + loops[1],
                                          "ended " + loops[0] + " disposed"};
  const auto ours = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    std::vector<std::string> mine;
    for (const std::string& e : events) {
      if (e.find(neurodmc::testing::TestLoopId("dispose")) != std::string::npos) mine.push_back(e);
    }
    return mine;
  };
  EXPECT_TRUE(neurodmc::testing::WaitUntil([&] { return ours().size() >= 3; }, kDeliveryTimeout));
  EXPECT_EQ(ours(), expected);
}

TEST(TypedReader, TakeNextTakesOneSampleAtATime) {
  Participant participant(neurodmc::testing::TestDomain());
  const std::string loop = neurodmc::testing::TestLoopId("take-next");
  TypedReader<Measurement> reader(participant);
  TypedWriter<Measurement> writer(participant);
  ASSERT_TRUE(writer.WaitForMatch(kMatchTimeout));
  for (std::uint64_t k = 0; k < 3; ++k) {
    ASSERT_TRUE(writer.Write(testing::MakeMeasurement(loop, k)));
  }
  // The samples of one instance from one writer arrive in order, one per TakeNext.
  std::vector<Measurement> ours;
  const auto end = std::chrono::steady_clock::now() + kDeliveryTimeout;
  while (ours.size() < 3 && std::chrono::steady_clock::now() < end) {
    if (!reader.WaitForData(milliseconds(200))) continue;
    Measurement m;
    fdds::SampleInfo info;
    ASSERT_TRUE(reader.TakeNext(m, &info));
    EXPECT_TRUE(info.valid_data);
    if (m.loop_id() == loop) ours.push_back(m);  // skip another process's samples
  }
  ASSERT_EQ(ours.size(), 3u);
  for (std::uint64_t k = 0; k < 3; ++k) EXPECT_EQ(ours[k], testing::MakeMeasurement(loop, k));
  Measurement none;
  EXPECT_FALSE(reader.TakeNext(none) && none.loop_id() == loop);
}

// The set-point topic is TRANSIENT_LOCAL, KEEP_LAST 1: a reader that joins later gets the
// latest value of every loop, and only that.
TEST(SetPointTopic, DeliversTheLatestValueToALateJoiner) {
  Participant publisher_side(neurodmc::testing::TestDomain());
  const std::string loop_a = neurodmc::testing::TestLoopId("sp-a");
  const std::string loop_b = neurodmc::testing::TestLoopId("sp-b");
  TypedWriter<SetPoint> writer(publisher_side);
  for (std::uint64_t k = 1; k <= 3; ++k)
    ASSERT_TRUE(writer.Write(testing::MakeSetPoint(loop_a, k)));
  ASSERT_TRUE(writer.Write(testing::MakeSetPoint(loop_b, 9)));

  Participant late_side(neurodmc::testing::TestDomain());
  Inbox<SetPoint> inbox;
  ReaderOptions<SetPoint> options;
  options.on_sample = [&](const SetPoint& p, const fdds::SampleInfo&) {
    if (p.loop_id() == loop_a || p.loop_id() == loop_b) inbox.Push(p);
  };
  TypedReader<SetPoint> late_reader(late_side, options);
  ASSERT_TRUE(inbox.WaitFor(2, kDeliveryTimeout));
  std::map<std::string, std::vector<SetPoint>> by_loop;
  for (const SetPoint& p : inbox.items()) by_loop[p.loop_id().to_string()].push_back(p);
  ASSERT_EQ(by_loop[loop_a].size(), 1u);
  EXPECT_EQ(by_loop[loop_a][0], testing::MakeSetPoint(loop_a, 3));
  ASSERT_EQ(by_loop[loop_b].size(), 1u);
  EXPECT_EQ(by_loop[loop_b][0], testing::MakeSetPoint(loop_b, 9));
}

// The control path is VOLATILE: what was written before a reader matched is not replayed,
// which is why a writer that must not lose the first sample waits for the match.
TEST(ControlPathTopic, DoesNotReplayOldSamplesToALateJoiner) {
  Participant participant(neurodmc::testing::TestDomain());
  const std::string loop = neurodmc::testing::TestLoopId("volatile");
  TypedWriter<Measurement> writer(participant);
  ASSERT_TRUE(writer.Write(testing::MakeMeasurement(loop, 0)));

  Inbox<Measurement> inbox;
  ReaderOptions<Measurement> options;
  options.on_sample = [&](const Measurement& m, const fdds::SampleInfo&) {
    if (m.loop_id() == loop) inbox.Push(m);
  };
  TypedReader<Measurement> reader(participant, options);
  ASSERT_TRUE(writer.WaitForMatch(kMatchTimeout));
  ASSERT_TRUE(writer.Write(testing::MakeMeasurement(loop, 1)));
  ASSERT_TRUE(inbox.WaitFor(1, kDeliveryTimeout));
  ASSERT_TRUE(writer.WaitForAcknowledgments(kDeliveryTimeout));
  const std::vector<Measurement> received = inbox.items();
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0].sequence_number(), 1u);
}

// The controller's pattern: reply from inside on_sample. In one process the reply's reader
// runs inside the reply's Write(), itself inside the measurement's Write(): no mutex of the
// layer is held across either, so this neither deadlocks nor mixes up samples.
TEST(TypedReader, ListenerCanReplyFromInsideOnSample) {
  Participant plant_side(neurodmc::testing::TestDomain());
  Participant controller_side(neurodmc::testing::TestDomain());
  const std::string loop = neurodmc::testing::TestLoopId("reply");
  constexpr std::uint64_t kSamples = 200;

  TypedWriter<ControlAction> control_writer(controller_side);
  ReaderOptions<Measurement> controller_options;
  controller_options.on_sample = [&](const Measurement& m, const fdds::SampleInfo&) {
    if (m.loop_id() != loop) return;
    ControlAction c = testing::MakeControlAction(loop, m.sequence_number());
    EXPECT_TRUE(control_writer.Write(c));
  };
  TypedReader<Measurement> controller(controller_side, controller_options);

  Inbox<std::uint64_t> answers;
  ReaderOptions<ControlAction> plant_options;
  plant_options.on_sample = [&](const ControlAction& c, const fdds::SampleInfo&) {
    if (c.loop_id() != loop) return;
    EXPECT_EQ(c, testing::MakeControlAction(loop, c.sequence_number()));
    answers.Push(c.sequence_number());
  };
  TypedReader<ControlAction> plant(plant_side, plant_options);
  TypedWriter<Measurement> measurement_writer(plant_side);
  ASSERT_TRUE(measurement_writer.WaitForMatch(kMatchTimeout));
  ASSERT_TRUE(control_writer.WaitForMatch(kMatchTimeout));

  // Lockstep: the next measurement goes out once the answer to the last one is in.
  for (std::uint64_t k = 0; k < kSamples; ++k) {
    ASSERT_TRUE(measurement_writer.Write(testing::MakeMeasurement(loop, k)));
    ASSERT_TRUE(answers.WaitFor(k + 1, kDeliveryTimeout)) << "no answer to " << k;
  }
  const std::vector<std::uint64_t> got = answers.items();
  ASSERT_EQ(got.size(), kSamples);
  for (std::uint64_t k = 0; k < kSamples; ++k) EXPECT_EQ(got[k], k);
}

// A writer given a deadline hears that it stopped writing (the shipped profiles set none:
// idl/README.md, "Why no endpoint sets a deadline"). The shipped reader requests none and is
// told nothing.
TEST(Deadline, AWriterGivenOneHearsItWentSilentAndTheShippedReaderIsNotTold) {
  Participant participant(neurodmc::testing::TestDomain());
  const std::string loop = neurodmc::testing::TestLoopId("deadline");
  Inbox<fdds::InstanceHandle_t> received;
  Inbox<fdds::InstanceHandle_t> reader_missed;
  Inbox<int> writer_missed;
  ReaderOptions<Measurement> reader_options;
  reader_options.on_sample = [&](const Measurement& m, const fdds::SampleInfo& info) {
    if (m.loop_id() == loop) received.Push(info.instance_handle);
  };
  reader_options.on_deadline_missed = [&](const fdds::RequestedDeadlineMissedStatus& s) {
    reader_missed.Push(s.last_instance_handle);
  };
  TypedReader<Measurement> reader(participant, reader_options);
  WriterOptions writer_options;
  writer_options.deadline = seconds(2);
  writer_options.on_deadline_missed = [&](const fdds::OfferedDeadlineMissedStatus& s) {
    writer_missed.Push(static_cast<int>(s.total_count));
  };
  TypedWriter<Measurement> writer(participant, writer_options);
  ASSERT_TRUE(writer.WaitForMatch(kMatchTimeout));
  for (std::uint64_t k = 0; k < 3; ++k)
    ASSERT_TRUE(writer.Write(testing::MakeMeasurement(loop, k)));
  ASSERT_TRUE(received.WaitFor(3, kDeliveryTimeout));
  const auto silent_since = std::chrono::steady_clock::now();

  // The offered deadline is 2 s: the writer's miss comes after that, and well before 10 s.
  ASSERT_TRUE(writer_missed.WaitFor(1, seconds(10)));
  EXPECT_GE(std::chrono::steady_clock::now() - silent_since, milliseconds(1500));
  EXPECT_TRUE(reader_missed.items().empty());
  EXPECT_EQ(reader.native()->get_qos().deadline().period, eprosima::fastrtps::c_TimeInfinite);
}

TEST(Deadline, CanBeShortenedForAFasterLoop) {
  Participant participant(neurodmc::testing::TestDomain());
  const std::string loop = neurodmc::testing::TestLoopId("deadline-short");
  Inbox<fdds::InstanceHandle_t> received;
  Inbox<fdds::InstanceHandle_t> missed;
  ReaderOptions<Measurement> reader_options;
  reader_options.deadline = milliseconds(200);
  reader_options.on_sample = [&](const Measurement& m, const fdds::SampleInfo& info) {
    if (m.loop_id() == loop) received.Push(info.instance_handle);
  };
  reader_options.on_deadline_missed = [&](const fdds::RequestedDeadlineMissedStatus& s) {
    missed.Push(s.last_instance_handle);
  };
  TypedReader<Measurement> reader(participant, reader_options);
  WriterOptions writer_options;
  writer_options.deadline = milliseconds(200);
  TypedWriter<Measurement> writer(participant, writer_options);
  EXPECT_EQ(reader.native()->get_qos().deadline().period,
            eprosima::fastrtps::Duration_t(0, 200000000));
  ASSERT_TRUE(writer.WaitForMatch(kMatchTimeout));
  ASSERT_TRUE(writer.Write(testing::MakeMeasurement(loop, 0)));
  ASSERT_TRUE(received.WaitFor(1, kDeliveryTimeout));
  const auto silent_since = std::chrono::steady_clock::now();
  const fdds::InstanceHandle_t silent_instance = received.items()[0];
  ASSERT_TRUE(missed.WaitUntil(
      [&](const std::vector<fdds::InstanceHandle_t>& m) {
        return std::find(m.begin(), m.end(), silent_instance) != m.end();
      },
      seconds(5)));
  EXPECT_LT(std::chrono::steady_clock::now() - silent_since, seconds(2));
}

// A reader asking for a shorter deadline than the writer offers does not match, and says so.
TEST(Deadline, AnIncompatibleRequestIsReportedAndDoesNotMatch) {
  Participant participant(neurodmc::testing::TestDomain());
  Inbox<int> incompatible;
  ReaderOptions<Measurement> reader_options;
  reader_options.deadline = milliseconds(100);  // the shipped writer offers none (infinite)
  reader_options.on_incompatible_qos = [&](const fdds::RequestedIncompatibleQosStatus& s) {
    incompatible.Push(static_cast<int>(s.last_policy_id));
  };
  TypedReader<Measurement> reader(participant, reader_options);
  Inbox<int> writer_incompatible;
  WriterOptions writer_options;
  writer_options.on_incompatible_qos = [&](const fdds::OfferedIncompatibleQosStatus& s) {
    writer_incompatible.Push(static_cast<int>(s.last_policy_id));
  };
  TypedWriter<Measurement> writer(participant, writer_options);
  ASSERT_TRUE(incompatible.WaitFor(1, kMatchTimeout));
  EXPECT_EQ(incompatible.items()[0], static_cast<int>(fdds::DEADLINE_QOS_POLICY_ID));
  ASSERT_TRUE(writer_incompatible.WaitFor(1, kMatchTimeout));
  EXPECT_EQ(writer_incompatible.items()[0], static_cast<int>(fdds::DEADLINE_QOS_POLICY_ID));
  // Every measurement writer here offers longer (none, or 200 ms), so this reader matches none.
  EXPECT_EQ(reader.matched_writers(), 0);
}

// A writer whose process dies is noticed: its participant is dropped after the 4 s discovery
// lease (the shipped reader requests no liveliness lease of its own), and the reader's
// matched writers fall. The writer runs in a child process, which the test kills with -9.
TEST(Liveliness, ReaderHearsThatAKilledWritersProcessIsGone) {
  const int domain = neurodmc::testing::TestDomain();
  const std::string loop = neurodmc::testing::TestLoopId("liveliness");
  Participant participant(domain);
  Inbox<Measurement> received;
  Inbox<fdds::InstanceHandle_t> publication;
  Inbox<fdds::SubscriptionMatchedStatus> matches;
  ReaderOptions<Measurement> options;
  options.on_sample = [&](const Measurement& m, const fdds::SampleInfo& info) {
    if (m.loop_id() != loop) return;
    received.Push(m);
    publication.Push(info.publication_handle);
  };
  options.on_subscription_matched = [&](const fdds::SubscriptionMatchedStatus& s) {
    matches.Push(s);
  };
  TypedReader<Measurement> reader(participant, options);

  const std::string path = NEURODMC_IDL_TEST_WRITER;
  const std::string domain_arg = std::to_string(domain);
  const std::string parent_arg = std::to_string(getpid());
  std::vector<char*> argv = {const_cast<char*>(path.c_str()), const_cast<char*>(domain_arg.c_str()),
                             const_cast<char*>(loop.c_str()), const_cast<char*>(parent_arg.c_str()),
                             nullptr};
  pid_t child = 0;
  ASSERT_EQ(posix_spawn(&child, path.c_str(), nullptr, nullptr, argv.data(), environ), 0) << path;
  struct Reaper {  // ends the child on every exit path of the test
    pid_t pid;
    ~Reaper() {
      if (pid > 0) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
      }
    }
  } reaper{child};

  // Samples cross the process boundary exactly.
  ASSERT_TRUE(received.WaitFor(3, seconds(20))) << "nothing from the writer process";
  const Measurement first = received.items()[0];
  EXPECT_EQ(first, testing::MakeMeasurement(loop, first.sequence_number()));
  const fdds::InstanceHandle_t writer_handle = publication.items()[0];

  ASSERT_EQ(kill(child, SIGKILL), 0);
  ASSERT_EQ(waitpid(child, nullptr, 0), child);
  reaper.pid = 0;
  const auto killed_at = std::chrono::steady_clock::now();

  // Wait, at most 10 s in all, for the reader to lose this writer.
  const auto give_up = killed_at + seconds(10);
  bool lost = false;
  for (std::size_t seen = 0; !lost && std::chrono::steady_clock::now() < give_up;) {
    const auto left =
        std::chrono::duration_cast<milliseconds>(give_up - std::chrono::steady_clock::now());
    if (!matches.WaitFor(seen + 1, left)) break;
    const std::vector<fdds::SubscriptionMatchedStatus> events = matches.items();
    for (; seen < events.size(); ++seen) {
      lost = lost || (events[seen].last_publication_handle == writer_handle &&
                      events[seen].current_count_change < 0);
    }
  }
  ASSERT_TRUE(lost) << "the reader did not lose the killed writer within 10 s";
  EXPECT_LT(std::chrono::steady_clock::now() - killed_at, seconds(8));
}

}  // namespace
}  // namespace neurodmc::dds
