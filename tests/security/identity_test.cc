// Identities under DDS Security: each role may create only the endpoints its permissions
// allow, and every process refuses to start on a bad identity, naming the file and the
// reason, before Fast DDS (whose own error says only that it could not create a participant).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"
#include "tests/integration/process_test_support.h"
#include "tests/security/test_keystore.h"
#include "tools/keystore/keystore.h"
#include "tools/process/transport_options.h"

namespace neurodmc::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// A participant with @p enclave's identity, made as our processes make theirs: disabled
// until every endpoint exists, then enabled.
dds::ParticipantOptions SecuredAsAProcess(const std::string& enclave) {
  dds::ParticipantOptions options;
  options.enable_later = true;
  options.security = process::CheckedSecurityFiles(enclave);
  return options;
}

// The error of enabling @p participant after making one writer of T on it ("" if none).
template <class T>
std::string RefusalOfWriter(int domain, const std::string& enclave) {
  dds::Participant participant(domain, SecuredAsAProcess(enclave));
  try {
    dds::TypedWriter<T> writer(participant);
    participant.Enable();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

TEST(IdentityTest, EachRoleMayCreateOnlyTheEndpointsItsPermissionsAllow) {
  const std::string folder = TestFolder("identity_roles");
  const std::string keystore =
      MakeTestKeystore(folder, {{"plant", "plant"}, {"monitor", "monitor"}});
  const int domain = TestDomain();
  const std::string monitor = keystore + "/monitor", plant = keystore + "/plant";

  const std::string monitor_control = RefusalOfWriter<neurodmc::ControlAction>(domain, monitor);
  EXPECT_NE(monitor_control.find("writer of topic 'neurodmc/control_action'"), std::string::npos)
      << monitor_control;
  EXPECT_NE(monitor_control.find(monitor + "/permissions.p7s"), std::string::npos)
      << monitor_control;
  const std::string monitor_command = RefusalOfWriter<neurodmc::OperatorCommand>(domain, monitor);
  EXPECT_NE(monitor_command.find("writer of topic 'neurodmc/operator_command'"), std::string::npos)
      << monitor_command;
  const std::string plant_control = RefusalOfWriter<neurodmc::ControlAction>(domain, plant);
  EXPECT_NE(plant_control.find("writer of topic 'neurodmc/control_action'"), std::string::npos)
      << plant_control;

  // What the roles do allow: the same participants start.
  EXPECT_EQ(RefusalOfWriter<neurodmc::Measurement>(domain, plant), "");
  dds::Participant reader_side(domain, SecuredAsAProcess(monitor));
  dds::TypedReader<neurodmc::ControlAction> controls(reader_side);
  EXPECT_NO_THROW(reader_side.Enable());
}

// Exit code and log of @p binary started with a bad identity @p enclave, by --security or
// (@p by_environment) by NEURODMC_SECURITY.
struct Refusal {
  std::optional<int> exit_code;
  std::string log;
};
Refusal StartWith(const std::string& folder, const std::string& binary, const std::string& enclave,
                  bool by_environment) {
  const LoopCommand command(TestDomain(), TestLoopId("refused"));
  std::vector<std::string> argv =
      command(binary, by_environment ? std::vector<std::string>{}
                                     : std::vector<std::string>{"--security", enclave});
  if (by_environment) argv.insert(argv.begin(), {"/usr/bin/env", "NEURODMC_SECURITY=" + enclave});
  const std::string log = folder + "/" + binary + ".log";
  process::ChildProcess child(argv, log);
  Refusal refusal;
  refusal.exit_code = child.Wait(30s);
  if (!refusal.exit_code) child.Stop();
  refusal.log = ReadFile(log);
  return refusal;
}

void CopyEnclave(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
}

TEST(IdentityTest, AProcessRefusesABadIdentityNamingTheFileAndTheReason) {
  const std::string folder = TestFolder("identity_refusals");
  const std::string keystore =
      MakeTestKeystore(folder, {{"plant", "plant"}, {"monitor", "monitor"}});
  // A certificate of another keystore's CA, in an enclave of this one.
  const std::string other = MakeTestKeystore(folder + "/other", {{"plant", "plant"}});
  const fs::path foreign = fs::path(keystore) / "foreign-plant";
  CopyEnclave(fs::path(keystore) / "plant", foreign);
  fs::copy_file(fs::path(other) / "plant" / "cert.pem", foreign / "cert.pem",
                fs::copy_options::overwrite_existing);
  fs::copy_file(fs::path(other) / "plant" / "key.pem", foreign / "key.pem",
                fs::copy_options::overwrite_existing);
  // A certificate that expired yesterday.
  keystore::IdentityOptions expired;
  expired.name = "expired-controller";
  expired.role = "controller";
  const auto now = std::chrono::system_clock::now();
  expired.validity = {now - 72h, now - 24h};
  const fs::path expired_enclave = keystore::AddIdentity(keystore, expired);
  // Permissions whose signed text was changed after signing (one topic renamed).
  const fs::path broken = fs::path(keystore) / "broken-monitor";
  CopyEnclave(fs::path(keystore) / "monitor", broken);
  std::string signed_permissions = ReadFile((broken / "permissions.p7s").string());
  const std::size_t topic = signed_permissions.find("neurodmc/measurement");
  ASSERT_NE(topic, std::string::npos) << signed_permissions;
  signed_permissions[topic + 9] = 'M';
  std::ofstream((broken / "permissions.p7s").string(), std::ios::trunc) << signed_permissions;

  struct Case {
    std::string binary;
    fs::path enclave;
    std::string file;
    std::string reason;
    bool by_environment;
  };
  for (const Case& c : {Case{"neurodmc-plant", foreign, "cert.pem", "another CA", false},
                        Case{"neurodmc-controller", expired_enclave, "cert.pem", "expired", false},
                        Case{"neurodmc-monitor", broken, "permissions.p7s", "signature", false},
                        Case{"neurodmc-plant", broken, "permissions.p7s", "signature", true}}) {
    SCOPED_TRACE(c.binary + " with " + c.enclave.string());
    const Refusal refusal = StartWith(folder, c.binary, c.enclave.string(), c.by_environment);
    ASSERT_TRUE(refusal.exit_code.has_value()) << "it did not refuse to start\n" << refusal.log;
    EXPECT_NE(*refusal.exit_code, 0) << refusal.log;
    EXPECT_NE(refusal.log.find(c.enclave.string()), std::string::npos) << refusal.log;
    EXPECT_NE(refusal.log.find(c.file + ": "), std::string::npos) << refusal.log;
    EXPECT_NE(refusal.log.find(c.reason), std::string::npos) << refusal.log;
    // Refused before Fast DDS was asked: its generic error never shows.
    EXPECT_EQ(refusal.log.find("could not create a participant"), std::string::npos) << refusal.log;
  }
}

}  // namespace
}  // namespace neurodmc::testing
