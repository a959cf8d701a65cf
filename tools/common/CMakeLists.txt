# What every layer may use, the core included: the random generator, time helpers, the
# configuration error. Header-only; included as "common/...".
add_library(neurodmc_common INTERFACE)
neurodmc_expose_headers(neurodmc_common FOLDER tools/common AS common)
