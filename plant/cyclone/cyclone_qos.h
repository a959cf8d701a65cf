#pragma once

// The Cyclone DDS QoS of the neurodmc wire contract, made to match idl/neurodmc_qos.xml
// (the Fast DDS profiles) policy by policy. An incompatible policy makes the endpoints
// silently not match, so each value below is the one the Fast DDS side offers or requests:
//
//   class        reliability  durability       history        deadline  liveliness
//   control path RELIABLE     VOLATILE         KEEP_LAST 1024 none      AUTOMATIC, 2 s
//   set point    RELIABLE     TRANSIENT_LOCAL  KEEP_LAST 1    none      AUTOMATIC, 2 s
//
// No endpoint sets a deadline. The leases are what the writers offer; readers request an
// infinite one (AsReaderQos), as the Fast DDS readers do, so any writer matches them and a
// Fast DDS reader that requests 2 s matches these writers. Data representation is XCDR1
// only: the types are @final, and a Cyclone writer on XCDR2 delivers nothing to Fast DDS 2.9.

#include <dds/dds.h>

namespace neurodmc::cyclone {

/// An owned dds_qos_t.
class Qos {
 public:
  Qos() : qos_(dds_create_qos()) {}
  ~Qos() { dds_delete_qos(qos_); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  Qos(Qos&& other) noexcept : qos_(other.qos_) { other.qos_ = nullptr; }
  Qos& operator=(Qos&&) = delete;
  const dds_qos_t* get() const { return qos_; }
  dds_qos_t* get() { return qos_; }

 private:
  dds_qos_t* qos_;
};

/// Measurement, Disturbance, ControlAction (neurodmc_control_path_writer / _reader).
Qos ControlPathQos();

/// ControllerStatus (neurodmc_status_writer / _reader): the control path's policies.
Qos StatusQos();

/// SetPoint (neurodmc_set_point_writer / _reader): a late joiner gets the latest value.
Qos SetPointQos();

/// A reader's QoS from its topic's: an infinite liveliness lease requested, as the Fast DDS
/// readers do (idl/README.md, "Why no endpoint sets a deadline"). Every writer matches it
/// on the lease.
Qos AsReaderQos(Qos qos);

}  // namespace neurodmc::cyclone
