#pragma once

#include "plant/transfer_function_matrix.h"

namespace neurodmc::testing {

// The paper's Wood-Berry column (Eq. 14), sampled every 3 min.
inline plant::TransferFunctionMatrix WoodBerryPaper() {
  return plant::TransferFunctionMatrix(
      2, 2, 1,
      {{12.8, 16.7, 1.0}, {-18.9, 21.0, 3.0}, {3.8, 14.9, 8.0},
       {6.6, 10.9, 7.0}, {-19.8, 14.4, 3.0}, {4.9, 13.2, 3.0}});
}
inline constexpr double kWoodBerrySampleTime = 3.0;

}  // namespace neurodmc::testing
