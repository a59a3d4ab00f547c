#pragma once
// The time a cache line takes to go from one core to another and back, measured by two threads
// passing a counter. Why the bench reports it: on a virtual machine the host may place the two
// cores near each other or far apart, and move them while the machine runs; the two-thread
// rate follows (at every step the threads exchange the lines at their blocks' boundary). A
// speedup quoted without it cannot be compared with another.
namespace silodem::app {

// Median of `rounds` measurements of `passes` round trips each, in ns, over the rounds in
// which both threads ran the whole time; 0 when none did: the process may run on one
// processor only, or the two threads had to share a core (a busy machine), or each round took
// longer than half a second.
double coreRoundTripNs(int rounds = 5, int passes = 20000);

}  // namespace silodem::app
