# What a run costs and how it is written down: the ISE per cycle (CycleAccumulator, the one
# computation the experiments, the plants and the monitor share), traces, CSV files written
# atomically, gnuplot figures. Knows no controller, plant or transport.
add_library(neurodmc_metrics
  cycle_accumulator.cc
  trace.cc
  atomic_file.cc
  csv_file.cc
  figure.cc
  axis_label.cc
)
neurodmc_expose_headers(neurodmc_metrics FOLDER tools/metrics)
target_link_libraries(neurodmc_metrics PUBLIC Eigen3::Eigen)
