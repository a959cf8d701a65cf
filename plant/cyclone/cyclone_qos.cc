#include "plant/cyclone/cyclone_qos.h"

namespace neurodmc::cyclone {
namespace {

// The XML's limits: up to 1024 loops (instances) per endpoint; the plant's ControlAction
// reader sees every loop of the domain.
constexpr int32_t kMaxInstances = 1024;
constexpr int32_t kControlPathDepth = 1024;
constexpr dds_duration_t kLivelinessLease = DDS_SECS(2);
// Fast DDS's default for RELIABLE writers: how long a write may block on a full history.
constexpr dds_duration_t kMaxBlockingTime = DDS_MSECS(100);

void SetCommon(dds_qos_t* qos) {
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, kMaxBlockingTime);
  dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, kLivelinessLease);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
}

}  // namespace

Qos ControlPathQos() {
  Qos qos;
  SetCommon(qos.get());
  dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, kControlPathDepth);
  dds_qset_resource_limits(qos.get(), kMaxInstances * kControlPathDepth, kMaxInstances,
                           kControlPathDepth);
  return qos;
}

Qos StatusQos() { return ControlPathQos(); }

Qos SetPointQos() {
  Qos qos;
  SetCommon(qos.get());
  dds_qset_durability(qos.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_resource_limits(qos.get(), kMaxInstances, kMaxInstances, 1);
  // TRANSIENT_LOCAL in Cyclone: the writer keeps its history for late joiners; the
  // durability service (for TRANSIENT) is not involved.
  return qos;
}

Qos AsReaderQos(Qos qos) {
  dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  return qos;
}

}  // namespace neurodmc::cyclone
