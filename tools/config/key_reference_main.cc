// neurodmc-config-keys: the reference of every configuration key, from the schemas that
// every process checks its files against:
//
//   ScenarioSchema() + PlantFileSchema() → Markdown → stdout or --out FILE
//
// tools/config/KEYS.md is its output; ctest fails when the two differ.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <string>

#include "tools/config/file_schemas.h"
#include "tools/process/process_support.h"

int main(int argc, char** argv) {
  CLI::App app{
      "neurodmc-config-keys: writes the reference of every key of a scenario file and a plant "
      "file (type, unit, default, meaning) in Markdown."};
  std::string out;
  app.add_option("--out", out, "write it to this file instead of stdout");
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  const std::string reference = neurodmc::config::ConfigKeyReference();
  if (out.empty()) {
    std::cout << reference;
    return 0;
  }
  std::ofstream file(out);
  file << reference;
  file.close();
  if (!file) {
    std::cerr << "neurodmc-config-keys: cannot write " << out << "\n";
    return 1;
  }
  return 0;
}
