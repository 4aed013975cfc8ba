// ThreadSanitizer's canary (scripts/sanitize.sh tsan): a race between the bodies of one
// mv::parallel_for must still be reported. The annotations in engine/parallel/ hide
// oneTBB's own code and state its hand-overs; if they ever ordered one body after
// another, races in our loops would go unseen and the clean TSan run would mean nothing.

#include <cstdio>
#include <vector>

#include "engine/parallel/parallel_for.hpp"

int main() {
  std::vector<long> total(1, 0);
  // Enough iterations that both threads run bodies; every body writes the same element.
  mv::parallel_for(0, 200000, [&](int i) { total[0] += i; });
  std::printf("race_canary: total %ld\n", total[0]);
  return 0;
}
