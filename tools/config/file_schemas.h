#pragma once

#include <string>

#include "tools/config/key_schema.h"

namespace neurodmc::config {

/// Every key a scenario file may hold (tools/scenarios/*.yaml). Every process that reads a
/// scenario checks the whole file against it, whichever sections it uses, so that all of
/// them give the same message for the same mistake.
const KeySpec& ScenarioSchema();

/// Every key a plant file may hold (plant/models/*.yaml).
const KeySpec& PlantFileSchema();

/// The reference of every key of both files, in Markdown: tools/config/KEYS.md is this text
/// (neurodmc-config-keys writes it; a test checks that the committed file has not drifted).
std::string ConfigKeyReference();

}  // namespace neurodmc::config
