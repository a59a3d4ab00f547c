#pragma once
// The time a cache line takes to go from one core to another and back, measured by two threads
// passing a counter. Why the bench reports it: on a virtual machine the host may place the two
// cores near each other or far apart, and move them while the machine runs; the two-thread
// rate follows (at every step the threads exchange the lines at their blocks' boundary). A
// speedup quoted without it cannot be compared with another.
namespace silodem::app {

// Median of `rounds` measurements of `passes` round trips each, in ns; 0 when the machine has
// a single processor (the two threads would take turns on one core).
double coreRoundTripNs(int rounds = 5, int passes = 20000);

}  // namespace silodem::app
