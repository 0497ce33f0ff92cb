#include <gtest/gtest.h>

#include "coxswain/control/los_pid.hpp"
#include "coxswain/sim/closed_loop.hpp"

using namespace coxswain;

TEST(Smoke, LosPidStraight) {
  ControllerContext ctx;
  ctx.path = StraightLine{0, 0, 0.7853981633974483};
  PlantTruth truth;
  truth.disturbance = *find_disturbance_preset("paper-weak");
  truth.deviation = {0.1, 0.1, 0.1};
  ctx.limits = truth.limits;
  LosPidController c(ctx, LosPidParams{});
  LoopConfig cfg;
  cfg.metrics.tail_start = 160;
  Recorder rec(record_columns(c, nullptr), record_capacity(cfg));
  VesselState s0{0, 20, 0, 0, 0, 0};
  RunResult r = simulate(cfg, truth, s0, c, &rec);
  EXPECT_EQ(r.status, RunStatus::ok);
  printf("iea_ye %g rms tail %g sat %g\n", r.metrics.iea_ye, r.metrics.rms_ye_tail, r.metrics.saturated_fraction_tau_r);
}
