// SPDX-License-Identifier: MIT
// Host benchmark of the floating, colliding floe field: Serial and OpenMP, N = 1e4 floes upward
// by x10.
// usage: floe_field_host [max_floes=100000] [steps=100] [min_floes=10000] [serial|omp|both=both]
#include <cstdlib>
#include <string>

#include "floe_field.hpp"
#if defined(ICEDEM_HAVE_OMP)
#include <omp.h>

#include "icedem/backends/omp.hpp"
#endif

int main(int argc, char** argv) {
  const std::size_t max_n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 100000;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 100;
  const std::size_t min_n = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 10000;  // the smoke test's tiny field
  const std::string which = argc > 4 ? argv[4] : "both";  // one backend alone: a large field in less time
#if defined(ICEDEM_HAVE_OMP)
  std::printf("omp threads: %d\n", omp_get_max_threads());
#endif
  icedem::bench::print_header();
  bool ok = true;
  for (std::size_t n = min_n; n <= max_n; n *= 10) {
    if (which != "omp") {
      const auto serial = icedem::bench::run_floe_field<icedem::backends::Serial>(n, steps);
      icedem::bench::print_row(serial);
      ok = ok && serial.ok;
    }
#if defined(ICEDEM_HAVE_OMP)
    if (which != "serial") {
      const auto omp = icedem::bench::run_floe_field<icedem::backends::Omp>(n, steps);
      icedem::bench::print_row(omp);
      ok = ok && omp.ok;
    }
#endif
  }
  return ok ? 0 : 1;
}
