#pragma once

#include <string>

// The QoS profiles shipped in idl/neurodmc_qos.xml, and how that file is found and loaded.
// The settings of each profile are described at the top of the XML file.

namespace neurodmc::dds {

/// The environment variable that names the QoS profile file.
inline constexpr char kQosFileEnvVar[] = "NEURODMC_QOS_FILE";
/// The file name of the profile file (in the source tree and next to the binaries).
inline constexpr char kQosFileName[] = "neurodmc_qos.xml";

// Participant profiles.
inline constexpr char kParticipantProfile[] = "neurodmc_participant";         // default transports
inline constexpr char kParticipantUdpProfile[] = "neurodmc_participant_udp";  // UDPv4 only

// Endpoint profiles: the control path (Measurement, Disturbance, ControlAction).
inline constexpr char kControlPathWriterProfile[] = "neurodmc_control_path_writer";
inline constexpr char kControlPathReaderProfile[] = "neurodmc_control_path_reader";
// ControllerStatus.
inline constexpr char kStatusWriterProfile[] = "neurodmc_status_writer";
inline constexpr char kStatusReaderProfile[] = "neurodmc_status_reader";
// SetPoint (TRANSIENT_LOCAL: a late joiner gets the latest value).
inline constexpr char kSetPointWriterProfile[] = "neurodmc_set_point_writer";
inline constexpr char kSetPointReaderProfile[] = "neurodmc_set_point_reader";
// OperatorCommand.
inline constexpr char kCommandWriterProfile[] = "neurodmc_command_writer";
inline constexpr char kCommandReaderProfile[] = "neurodmc_command_reader";

/// Finds the QoS profile file. In order: @p explicit_path if it is not empty; else the file
/// named by $NEURODMC_QOS_FILE if that is set and not empty; else neurodmc_qos.xml next to
/// the running binary, or in ../idl/ from it (the build tree: build/bin/ and build/tests/
/// sit beside build/idl/); else the build-tree copy and then the source file, whose paths
/// are compiled in.
/// @throws std::runtime_error if the explicit path or the environment variable names a
///         file that does not exist (a wrong path is never silently replaced), or if no
///         candidate exists; the message names every place tried.
std::string FindQosProfileFile(const std::string& explicit_path = {});

/// Loads the profiles of @p path into Fast DDS's DomainParticipantFactory. Each file is
/// loaded once per process (later calls with the same file return at once); thread-safe.
/// Participant calls this for its file; call it directly only to add a file of extra
/// profiles with other names: Fast DDS keeps the first definition of a profile name and
/// merely logs an error for a redefinition.
/// @throws std::runtime_error if Fast DDS refuses the file (missing, or not valid XML
///         profiles); Fast DDS logs the details.
void LoadQosProfiles(const std::string& path);

}  // namespace neurodmc::dds
