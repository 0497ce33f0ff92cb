// The optimizer stages (optimizer.hpp), on NLopt's C interface.
#include "optimizer.hpp"

#include <nlopt.h>

#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>

namespace coxswain::detail {
namespace {

nlopt_algorithm algorithm(const std::string& name) {
  if (name == "crs2_lm") return NLOPT_GN_CRS2_LM;
  if (name == "isres") return NLOPT_GN_ISRES;
  if (name == "direct_l") return NLOPT_GN_DIRECT_L;
  if (name == "bobyqa") return NLOPT_LN_BOBYQA;
  if (name == "sbplx") return NLOPT_LN_SBPLX;
  if (name == "neldermead") return NLOPT_LN_NELDERMEAD;
  if (name == "cobyla") return NLOPT_LN_COBYLA;
  throw std::invalid_argument("unknown NLopt algorithm " + name);  // read_tune_spec refuses it
}

struct Call {
  const UnitObjective* f;
  const char* stage;
  nlopt_opt opt;
  long long left;  // calls this stage may still make
  std::vector<double>* best_z;
  double* best;
  std::exception_ptr error;
};

double trampoline(unsigned n, const double* x, double*, void* data) {
  auto* c = static_cast<Call*>(data);
  if (c->error || c->left <= 0) {
    nlopt_force_stop(c->opt);
    return std::numeric_limits<double>::max();
  }
  --c->left;
  try {
    std::vector<double> z(x, x + n);
    const double v = (*c->f)(z, c->stage);
    if (v < *c->best) {
      *c->best = v;
      *c->best_z = z;
    }
    return v;
  } catch (...) {
    c->error = std::current_exception();
    nlopt_force_stop(c->opt);
    return std::numeric_limits<double>::max();
  }
}

/// Runs one stage from best_z with at most `calls` calls; best_z and best follow the calls.
void stage(const TuneStage& st, bool local, const char* name, long long calls,
           const UnitObjective& f, std::vector<double>& best_z, double& best) {
  if (st.algorithm == "none" || calls <= 0) return;
  const unsigned n = static_cast<unsigned>(best_z.size());
  std::unique_ptr<nlopt_opt_s, void (*)(nlopt_opt)> opt(nlopt_create(algorithm(st.algorithm), n),
                                                        nlopt_destroy);
  if (!opt) throw std::bad_alloc();
  Call c{&f, name, opt.get(), calls, &best_z, &best, nullptr};
  nlopt_set_min_objective(opt.get(), trampoline, &c);
  nlopt_set_lower_bounds1(opt.get(), 0.0);
  nlopt_set_upper_bounds1(opt.get(), 1.0);
  // NLopt counts its own calls; our counter `left` is the bound that matters (force_stop).
  nlopt_set_maxeval(opt.get(), static_cast<int>(std::min<long long>(calls, 1 << 30)));
  if (st.population) nlopt_set_population(opt.get(), st.population);
  if (local) {
    const std::vector<double> dx(n, st.initial_step);
    nlopt_set_initial_step(opt.get(), dx.data());
    if (st.xtol_rel > 0) nlopt_set_xtol_rel(opt.get(), st.xtol_rel);
    if (st.ftol_rel > 0) nlopt_set_ftol_rel(opt.get(), st.ftol_rel);
  }
  std::vector<double> x = best_z;
  double fx = 0.0;
  const nlopt_result r = nlopt_optimize(opt.get(), x.data(), &fx);
  if (c.error) std::rethrow_exception(c.error);
  if (r == NLOPT_OUT_OF_MEMORY) throw std::bad_alloc();
  if (r == NLOPT_INVALID_ARGS)
    throw std::invalid_argument(std::string("NLopt refused the arguments of ") + name + " " +
                                st.algorithm);
  // Any other result (success, maxeval, roundoff-limited, forced stop at the budget) ends the
  // stage; the best point is what the calls saw.
}

}  // namespace

void optimize(const TuneSpec& spec, long long budget, const std::vector<double>& z0,
              const UnitObjective& f) {
  if (budget < 1) return;
  std::vector<double> best_z = z0;
  double best = f(z0, "start");
  const long long rest = budget - 1;
  const long long global = spec.global.algorithm == "none" || spec.local.algorithm == "none"
                               ? (spec.global.algorithm == "none" ? 0 : rest)
                               : std::llround(static_cast<double>(rest) * spec.global.fraction);
  nlopt_srand(spec.seed);
  long long used = 0;
  {
    // Counts the global stage's calls (it may stop before its share).
    const UnitObjective counted = [&](const std::vector<double>& z, const char* s) {
      ++used;
      return f(z, s);
    };
    stage(spec.global, false, "global", global, counted, best_z, best);
  }
  stage(spec.local, true, "local", rest - used, f, best_z, best);
}

}  // namespace coxswain::detail
