// robust: a base function averaged over K noisy episodes with random start poses. The episodes
// themselves are run by the Evaluator (it owns the noise hooks of the kernel); this file holds
// the function's parameters, their checks and the protocol it hands the kernel.
#include <fmt/core.h>

#include <algorithm>
#include <vector>

#include "mightysim/core/error.hpp"
#include "mightysim/fitness/fitness.hpp"

namespace mightysim {

namespace {

// The share of the start box [low, high]^2 that no obstacle covers: the box is cut along every
// obstacle edge inside it, and each piece is free or covered as a whole (its centre tells).
double free_share_of_start_box(const std::vector<Rect>& obstacles, double low, double high) {
  if (!(high > low)) {  // a point
    for (const Rect& o : obstacles)
      if (o.contains(low, low)) return 0.0;
    return 1.0;
  }
  std::vector<double> xs = {low, high}, ys = {low, high};
  for (const Rect& o : obstacles) {
    for (const double x : {o.x0, o.x1})
      if (x > low && x < high) xs.push_back(x);
    for (const double y : {o.y0, o.y1})
      if (y > low && y < high) ys.push_back(y);
  }
  for (auto* cuts : {&xs, &ys}) {
    std::sort(cuts->begin(), cuts->end());
    cuts->erase(std::unique(cuts->begin(), cuts->end()), cuts->end());
  }
  double free_area = 0;
  for (std::size_t i = 0; i + 1 < xs.size(); ++i)
    for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
      const double cx = (xs[i] + xs[i + 1]) / 2, cy = (ys[j] + ys[j + 1]) / 2;
      bool covered = false;
      for (const Rect& o : obstacles) covered = covered || o.contains(cx, cy);
      if (!covered) free_area += (xs[i + 1] - xs[i]) * (ys[j + 1] - ys[j]);
    }
  return free_area / ((high - low) * (high - low));
}

}  // namespace

double robust_start_box_free_share(const FitnessConfig& c, const FitnessContext& context) {
  return free_share_of_start_box(context.obstacles, fitness_real(c, "start_low"),
                                 fitness_real(c, "start_high"));
}

FitnessFunction robust_function() {
  return {
      "robust",
      "the base function averaged over `episodes` episodes, each with a random start pose (uniform "
      "in "
      "[start_low, start_high]^2, uniform heading), Gaussian noise on the dx and dy inputs, "
      "whisker "
      "flips and Gaussian motor noise; all particles of a generation see the same episodes (common "
      "random numbers), new ones each generation. Components are means over the episodes; cells, "
      "bonuses and steps are totals",
      {{"base", "two_phase", FitnessParameterKind::name, "any function but robust",
        "the function averaged"},
       {"episodes", "5", FitnessParameterKind::count, "[1, 1000]", "episodes per evaluation (K)"},
       {"random_start", "true", FitnessParameterKind::boolean, "true or false",
        "draw the start pose; false keeps world.start"},
       {"start_low", "2", FitnessParameterKind::real, "inside the world",
        "lower corner of the start box"},
       {"start_high", "18", FitnessParameterKind::real, "inside the world",
        "upper corner of the start box"},
       {"sensor_noise", "0.02", FitnessParameterKind::real, ">= 0",
        "sd of the noise added to the dx, dy inputs"},
       {"whisker_flip", "0.01", FitnessParameterKind::real, "[0, 1]",
        "probability that a whisker reading flips"},
       {"motor_noise", "0.05", FitnessParameterKind::real, ">= 0",
        "sd of the noise added to each wheel command (then clamped to [-1, 1])"}},
      [](const FitnessConfig& c, const FitnessContext& context) {
        const std::string base = fitness_text(c, "base");
        const FitnessFunction* f = find_fitness_function(base);
        if (!f || f->wraps_a_base)
          throw InputError(
              fmt::format("fitness.base = {}: must name a function other than robust", base));
        const double episodes = fitness_real(c, "episodes");
        if (!(episodes >= 1 && episodes <= 1000))
          throw InputError(fmt::format("fitness.episodes = {}: must be in [1, 1000]",
                                       fitness_text(c, "episodes")));
        const double low = fitness_real(c, "start_low"), high = fitness_real(c, "start_high");
        if (!(low <= high && low >= 0 &&
              high <= std::min(context.world_width, context.world_height)))
          throw InputError(fmt::format(
              "fitness.start_low/start_high = {} {}: need 0 <= low <= high inside the world", low,
              high));
        for (const char* key : {"sensor_noise", "motor_noise"})
          if (!(fitness_real(c, key) >= 0))
            throw InputError(
                fmt::format("fitness.{} = {}: must be >= 0", key, fitness_text(c, key)));
        // Random starts are redrawn while inside an obstacle: at least 1% of the box must be
        // free, so that 10000 draws (the evaluator's limit) never all fail (0.99^10000 ~ 1e-44).
        if (fitness_bool(c, "random_start")) {
          const double free = robust_start_box_free_share(c, context);
          if (free < kRobustMinFreeStartShare)
            throw InputError(fmt::format(
                "fitness.start_low/start_high = {} {}: the start box [{}, {}]^2 lies inside "
                "obstacles (world.obstacle) but for {:.3g}% of it; at least {}% must be free",
                fitness_text(c, "start_low"), fitness_text(c, "start_high"), low, high, 100 * free,
                100 * kRobustMinFreeStartShare));
        }
        const double flip = fitness_real(c, "whisker_flip");
        if (!(flip >= 0 && flip <= 1))
          throw InputError(fmt::format("fitness.whisker_flip = {}: must be in [0, 1]",
                                       fitness_text(c, "whisker_flip")));
      },
      [](const FitnessConfig& c, const FitnessContext& context) {
        FitnessConfig base = c;
        base.function = fitness_text(c, "base");
        FitnessPlan plan = fitness_plan(base, context);
        RobustProtocol& robust = plan.robust.emplace();
        robust.episodes = static_cast<int>(fitness_real(c, "episodes"));
        robust.random_start = fitness_bool(c, "random_start");
        robust.start_low = fitness_real(c, "start_low");
        robust.start_high = fitness_real(c, "start_high");
        robust.sensor_sd = fitness_real(c, "sensor_noise");
        robust.flip_p = fitness_real(c, "whisker_flip");
        robust.motor_sd = fitness_real(c, "motor_noise");
        return plan;
      },
      // Components are means over the episodes, so the base function's bound holds.
      [](const FitnessConfig& c, const FitnessContext& context) -> std::optional<double> {
        FitnessConfig base = c;
        base.function = fitness_text(c, "base");
        return fitness_max(base, context);
      },
      /*wraps_a_base=*/true};
}

}  // namespace mightysim
