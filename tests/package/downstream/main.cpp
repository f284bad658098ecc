// Uses an installed mightysim: a Welch t-test through the statistics API and a one-generation
// training through the library API, each checked. Exits 1 on any mismatch.
#include <cmath>
#include <cstdio>
#include <vector>

#include "mightysim/config/loader.hpp"
#include "mightysim/experiment/training.hpp"
#include "mightysim/sim/evaluator.hpp"
#include "mightysim/stats/two_sample.hpp"

namespace {

int failures = 0;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "mismatch: %s\n", what);
    ++failures;
  }
}

bool near(double value, double expected, double relative) {
  return std::abs(value - expected) <= relative * std::abs(expected);
}

void check_welch() {
  const std::vector<double> a{12.1, 14.3, 13.8, 15.2, 11.9};
  const std::vector<double> b{10.2, 9.8, 11.5, 10.9, 12.0, 10.4};
  // Reference values from mpmath's regularized incomplete beta, independent of Boost.Math:
  //   python3 -c "from mpmath import *; mp.dps=30; a=[mpf(x) for x in
  //   '12.1 14.3 13.8 15.2 11.9'.split()]; b=[mpf(x) for x in
  //   '10.2 9.8 11.5 10.9 12.0 10.4'.split()]; mv=lambda x: (sum(x)/len(x),
  //   sum((y-sum(x)/len(x))**2 for y in x)/(len(x)-1)); (ma,va),(mb,vb)=mv(a),mv(b);
  //   sa,sb=va/5,vb/6; t=(ma-mb)/sqrt(sa+sb); df=(sa+sb)**2/(sa**2/4+sb**2/5);
  //   p=lambda d: betainc(d/2,0.5,0,d/(d+t*t),regularized=True); print(t,df,p(df),p(6))"
  const mightysim::stats::WelchTTestResult welch = mightysim::stats::welch_t_test(a, b);
  check(welch.t && near(*welch.t, 3.68191806378587817, 1e-12), "Welch t = 3.681918063785878");
  check(welch.df && near(*welch.df, 6.19246854696165432, 1e-12), "Welch df = 6.192468546961654");
  check(
      welch.p_two_tail_unrounded && near(*welch.p_two_tail_unrounded, 0.00974372852292968789, 1e-9),
      "two-sided p (unrounded df) = 0.009743728522929688");
  // The ToolPak convention: p with the df rounded to 6.
  check(welch.df_rounded == 6.0, "rounded df = 6");
  check(welch.p_two_tail && near(*welch.p_two_tail, 0.0103071643068336740, 1e-9),
        "two-sided p (df 6) = 0.010307164306833674");
}

void check_training() {
  // The model's defaults, with the swarm and the run made small, from plain key -> values text.
  const mightysim::ModelConfig config = mightysim::build_model_config(
      {{"pso.particles", {"4"}}, {"pso.generations", {"1"}}}, mightysim::OptionSources{});
  const std::uint64_t seed = 7;
  std::vector<mightysim::GenerationLog> curve;
  const mightysim::TrainingResult first = mightysim::train(
      config, seed, [&](const mightysim::GenerationLog& log) { curve.push_back(log); });
  const mightysim::TrainingResult again = mightysim::train(config, seed, {});

  // Generation 0 (the initial swarm) and generation 1: generations.csv's two lines.
  check(curve.size() == 2 && curve[0].generation == 0 && curve[1].generation == 1,
        "the curve has generations 0 and 1");
  const mightysim::EpisodeResult& best = first.best_result;
  check(curve.size() == 2 && curve[1].gbest_fitness == best.fitness &&
            curve[0].gbest_fitness <= curve[1].gbest_fitness,
        "the curve's last gbest is the result's fitness, never decreasing");
  check(best.fitness >= 0 && best.fitness <= 10400, "fitness in [0, 10400] (docs/model.md)");
  check(best.fitness == best.coverage + best.charge, "fitness = coverage + charge");
  check(again.best.values == first.best.values && again.best_result == best,
        "the same seed gives the same weights and result");
  check(!first.best_path.empty(), "the best path is recorded");
  // The kernel evaluates a network from a clean state: the gbest's fitness again.
  mightysim::Evaluator evaluator(config);
  check(evaluator.evaluate_one(first.best.values) == best, "the Evaluator reproduces the gbest");
  std::printf("Welch t-test checked; one generation trained: best fitness %.17g (seed %llu)\n",
              best.fitness, static_cast<unsigned long long>(seed));
}

}  // namespace

int main() {
  check_welch();
  check_training();
  return failures == 0 ? 0 : 1;
}
