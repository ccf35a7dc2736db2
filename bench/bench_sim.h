#pragma once
// graphprox bench sim: random-walk simulator stepping on one thread, in
// agent-steps per second (policy and step, and the step alone), on a 40x40
// warehouse with 30 robots and a 160x60 one with 300.

namespace gp::bench {

int run_bench_sim(bool json, double seconds);

}  // namespace gp::bench
