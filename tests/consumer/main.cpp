// Embeds the library the way a user's own loop would: a shipped scenario, its controller, one run.
#include <cstdio>

#include "coxswain/experiment/run.hpp"

int main() {
  const coxswain::Scenario s = coxswain::load_scenario("paper/straight-weak", {"duration=5"});
  const coxswain::RunArtifacts run = coxswain::run_scenario(s);
  std::printf("%s %s iea_ye=%g\n", run.controller.c_str(),
              run.result.status == coxswain::RunStatus::ok ? "ok" : "diverged",
              run.result.metrics.iea_ye);
  return run.result.status == coxswain::RunStatus::ok ? 0 : 1;
}
