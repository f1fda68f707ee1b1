// main() of the bench drivers that call the C API: runs bench_main() and
// turns a failed lfd call (lfd::cpp::check throws lfd::cpp::Error) into
// "<program>: LFD_E_...: <message>" on stderr and exit status 1. Include it
// in exactly one file of a driver, which defines bench_main.
#ifndef LFD_BENCH_BENCH_MAIN_H_
#define LFD_BENCH_BENCH_MAIN_H_

#include <cstdio>

#include "lfd/lfd.hpp"

int bench_main(int argc, char** argv);

int main(int argc, char** argv) {
  try {
    return bench_main(argc, argv);
  } catch (const lfd::cpp::Error& e) {
    std::fprintf(stderr, "%s: %s: %s\n", argc > 0 ? argv[0] : "bench", e.status_name(),
                 e.what());
    return 1;
  }
}

#endif  // LFD_BENCH_BENCH_MAIN_H_
