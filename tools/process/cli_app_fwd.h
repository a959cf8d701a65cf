#pragma once

// CLI11's parser, declared only. A header that just names CLI::App need not include
// <CLI/CLI.hpp>, which costs about 5 s of compile time in every file that does (its
// validators are objects each file constructs); the .cc that adds the options includes it.

namespace CLI {  // NOLINT(readability-identifier-naming): CLI11 names it
class App;
}  // namespace CLI
