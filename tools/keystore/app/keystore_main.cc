// neurodmc-keystore: the DDS Security keystore of a neurodmc installation.
//
//   init DIR        → DIR/private/ca.key.pem, DIR/public/ca.cert.pem, DIR/governance.xml
//   add DIR NAME    → DIR/NAME/: key, certificate (CN=NAME,OU=ROLE,O=neurodmc), the CA's
//                     certificate twice, signed governance, signed permissions of ROLE
//   check DIR NAME  → every problem as "FILE: reason", or one OK line
//
// Exit codes: 0 ok, 1 problems found (or a failure), 2 a bad command line or a refusal.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "tools/keystore/enclave_check.h"
#include "tools/keystore/enclave_layout.h"
#include "tools/keystore/keystore.h"
#include "tools/keystore/keystore_refusal.h"
#include "tools/keystore/roles.h"
#include "tools/keystore/validity.h"
#include "tools/process/process_support.h"

namespace {

namespace fs = std::filesystem;
namespace keystore = neurodmc::keystore;
namespace process = neurodmc::process;

constexpr int kExitProblems = 1;

struct Options {
  std::string dir;
  std::string name;
  std::string role;
  std::string loop;
  int ca_days = 3650;
  int identity_days = 365;
  bool force = false;
  bool cyclone = false;
  std::string protection = "full";
};

// Prints one enclave's report; true if it has no problem.
bool PrintReport(const fs::path& enclave) {
  const keystore::EnclaveReport report = keystore::InspectEnclave(enclave);
  for (const keystore::EnclaveProblem& problem : report.problems) {
    std::printf("%s: %s\n", problem.file.c_str(), problem.reason.c_str());
  }
  if (!report.problems.empty()) {
    std::printf("%s: %zu problem%s\n", enclave.string().c_str(), report.problems.size(),
                report.problems.size() == 1 ? "" : "s");
    return false;
  }
  std::printf("OK %s: %s, role %s, expires %s\n", enclave.string().c_str(), report.subject.c_str(),
              report.role.c_str(), report.expires.c_str());
  return true;
}

int Init(const Options& options) {
  keystore::KeystoreOptions settings;
  settings.validity = keystore::ValidityFromNow(options.ca_days);
  settings.protection = keystore::ParseProtection(options.protection);
  keystore::CreateKeystore(options.dir, settings);
  std::printf(
      "created the CA of %s (expires %s) and its governance; the CA's key is %s (keep it "
      "off the devices)\nnext: neurodmc-keystore add %s NAME --role ROLE\n",
      options.dir.c_str(), keystore::FormatUtc(settings.validity.not_after).c_str(),
      (fs::path(options.dir) / keystore::kCaPrivateKeyFile).string().c_str(), options.dir.c_str());
  return process::kExitOk;
}

int Add(const Options& options) {
  keystore::IdentityOptions identity;
  identity.name = options.name;
  identity.role = options.role;
  identity.validity = keystore::ValidityFromNow(options.identity_days);
  identity.force = options.force;
  identity.cyclone = options.cyclone;
  identity.loop = options.loop;
  const fs::path enclave = keystore::AddIdentity(options.dir, identity);
  std::printf("created %s: copy this folder to the device of the %s process\n",
              enclave.string().c_str(), options.role.c_str());
  return PrintReport(enclave) ? process::kExitOk : kExitProblems;
}

// DIR NAME, DIR/NAME itself, or a keystore's root: each of its enclaves.
int Check(const Options& options) {
  const fs::path dir(options.dir);
  if (!options.name.empty()) {
    keystore::RequireEnclaveName(options.name);
    return PrintReport(dir / options.name) ? process::kExitOk : kExitProblems;
  }
  if (!fs::exists(dir / keystore::kCaCertificateFile)) {
    return PrintReport(dir) ? process::kExitOk : kExitProblems;
  }
  std::vector<fs::path> enclaves;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && name != "private" && name != "public" && name.front() != '.') {
      enclaves.push_back(entry.path());
    }
  }
  if (enclaves.empty()) {
    std::printf(
        "%s: a keystore without enclaves (add one: neurodmc-keystore add %s NAME --role "
        "ROLE)\n",
        dir.string().c_str(), dir.string().c_str());
    return kExitProblems;
  }
  std::sort(enclaves.begin(), enclaves.end());
  bool all_ok = true;
  for (const fs::path& enclave : enclaves) all_ok = PrintReport(enclave) && all_ok;
  return all_ok ? process::kExitOk : kExitProblems;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "neurodmc-keystore: the DDS Security keystore (builtin PKI-DH authentication, "
      "Access-Permissions, AES-GCM-GMAC encryption). One CA signs every identity, the "
      "governance and every permissions file; each process gets an enclave folder, "
      "KEYSTORE/NAME, to copy to its device. Keys are EC prime256v1, signatures SHA-256. "
      "Exit codes: 0 ok, 1 problems found, 2 a bad command line or a refusal."};
  app.footer("Roles (what each may publish and subscribe to; everything else is denied):\n" +
             keystore::RoleTable());
  app.require_subcommand(1);
  Options options;

  CLI::App* init = app.add_subcommand(
      "init", "create the CA and the signed governance in DIR (refuses a DIR that has a CA)");
  init->add_option("DIR", options.dir, "the keystore folder")->required();
  init->add_option("--days", options.ca_days, "the CA's validity in days")
      ->check(CLI::Range(1, 36500))
      ->capture_default_str();
  init->add_option("--protection", options.protection,
                   "full: every topic's submessages and payloads encrypted (any vendor can "
                   "join); payload: payloads only, a faster round trip, Fast DDS processes "
                   "only (a Cyclone DDS reader gets no data from a Fast DDS writer)")
      ->check(CLI::IsMember({"full", "payload"}))
      ->capture_default_str();

  CLI::App* add = app.add_subcommand(
      "add",
      "create the enclave DIR/NAME: a key, a certificate CN=NAME,OU=ROLE,O=neurodmc "
      "and the signed permissions of ROLE");
  add->add_option("DIR", options.dir, "the keystore folder (made by init)")->required();
  add->add_option("NAME", options.name, "the enclave's name: letters, digits, _ . -")->required();
  add->add_option("--role", options.role, "what the process may do: " + keystore::RoleNames());
  add->add_option("--days", options.identity_days,
                  "the certificate's (and permissions') validity in days")
      ->check(CLI::Range(1, 36500))
      ->capture_default_str();
  add->add_flag("--force", options.force, "replace an existing enclave of that NAME");
  add->add_flag("--cyclone", options.cyclone,
                "an identity for a Cyclone DDS participant (neurodmc-cyclone-plant): its "
                "subject makes it start every handshake with the Fast DDS participants, the "
                "one order in which the two vendors' handshakes complete");
  add->add_option("--loop", options.loop,
                  "refused: permissions cannot be narrowed to a loop (they grant by topic, and "
                  "loops share the topics, keyed by loop_id)");

  CLI::App* check = app.add_subcommand(
      "check",
      "check the enclave DIR/NAME (or the enclave folder DIR, or every enclave of "
      "the keystore DIR) as Fast DDS will use it; prints FILE: reason per problem");
  check->add_option("DIR", options.dir, "the keystore folder, or an enclave folder")->required();
  check->add_option("NAME", options.name, "the enclave's name");

  if (const auto code = process::ParseCommandLine(app, argc, argv)) return *code;
  return process::RunProcess("neurodmc-keystore", [&] {
    try {
      if (init->parsed()) return Init(options);
      if (add->parsed()) return Add(options);
      return Check(options);
    } catch (const keystore::KeystoreRefusal& e) {
      std::cerr << "neurodmc-keystore: refused: " << e.what() << "\n";
      return static_cast<int>(process::kExitBadConfig);
    }
  });
}
