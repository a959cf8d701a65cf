#include "tools/metrics/trace.h"

namespace neurodmc::metrics {

void Trace::Resize(int samples, int ny, int nu, int nd) {
  time.resize(samples);
  y.resize(samples, ny);
  r.resize(samples, ny);
  d.resize(samples, nd);
  u.resize(samples, nu);
  u_dmc.resize(samples, nu);
  u_network.resize(samples, nu);
  delta_u_model.resize(samples, nu);
  delta_u_disturbance.resize(samples, nu);
}

}  // namespace neurodmc::metrics
