// How long a repeating sequence of unpredictable branch outcomes this machine's branch
// predictor learns. A settled packing repeats its branches step after step (which listed pairs
// touch, where each grain's entries end), so a small packing's step can be learnt whole while a
// large one's cannot: this tells the sizes at which `silodem bench` times a predictor that
// knows the step (engine/README.md, "What a grain costs at scale").
//
//   g++ -O2 -o /tmp/branch_capacity bench/branch_capacity.cpp && /tmp/branch_capacity
//
// Each line: n outcomes (75 % taken, at random, the same n every round), ns per outcome.
// A flat low time means the predictor has learnt the whole sequence; past its capacity the
// time rises by the cost of the mispredictions.
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

int main() {
  for (int n : {1000, 4000, 8000, 16000, 32000, 64000, 128000, 256000}) {
    std::vector<unsigned char> taken(n);
    std::mt19937 rng(1);
    for (auto& t : taken) t = rng() % 100 < 75;
    std::vector<double> a(n, 1.0);
    double sum = 0;
    const long rounds = 200000000L / n;
    const auto t0 = std::chrono::steady_clock::now();
    for (long r = 0; r < rounds; ++r)
      for (int i = 0; i < n; ++i) {
        if (taken[i]) sum += a[i];
        else a[i] = 1.0;
        asm volatile("" ::: "memory");  // keeps the branch a branch
      }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("n = %6d  %.2f ns an outcome  (sum %g)\n", n, s * 1e9 / (static_cast<double>(rounds) * n), sum);
  }
}
