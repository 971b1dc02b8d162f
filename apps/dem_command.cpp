#include "apps/dem_command.hpp"

#include <fmt/format.h>

#include <iostream>

#include "core/error.hpp"
#include "core/output_folder.hpp"
#include "dem/config.hpp"
#include "dem/output.hpp"
#include "dem/plan.hpp"

namespace rocklab::apps {

namespace {

// The run's cost before anything is built: refused past the machine or the limits, else told.
void Plan(const dem::SceneConfig& config, const AppContext& context, int runs = 1) {
  dem::CostLimits limits;
  limits.allow_long = context.allow_long;
  const dem::ScenePlan plan = dem::CheckedPlan(config, limits, runs);
  if (!context.quiet) {
    std::cerr << "rocklab: plan: " << plan.Describe()
              << (runs > 1 ? fmt::format(" for {} runs", runs) : "") << '\n';
  }
}

void RunDem(const ConfigArgs& args, const AppContext& context) {
  const auto config = core::LoadConfig<dem::SceneConfig>(args.config);
  Plan(config, context);
  auto out = core::OutputFolder::Begin(args.out, context.force, {args.config});
  auto progress = context.MakeProgress();
  const dem::RunOutcome run = dem::RunAndWrite(config, out, *progress);
  out.Commit();
  const dem::SceneResult& r = run.result;
  for (const auto& warning : r.warnings) std::cerr << "rocklab: warning: " << warning << '\n';
  if (context.quiet) return;
  for (const auto& note : r.notes) std::cerr << "rocklab: note: " << note << '\n';
  std::cout << fmt::format(
      "{} particles, {} bonds, {} steps of {:.3g} s: peak stress {:.4g} MPa at strain {:.3g}; "
      "{} bonds broke in tension, {} in shear ({})\n",
      r.particles, r.bonds, r.steps, r.time_step, r.peak_stress * 1e-6, r.strain_at_peak,
      run.broken_tension, run.broken_shear,
      r.stop_rule ? "stopped after the peak" : "stopped at max_strain");
  std::cout << "results in " << out.final_path().string() << '\n';
}

void RunGrains(const ConfigArgs& args, const AppContext& context) {
  const auto config = core::LoadConfig<dem::SceneConfig>(args.config);
  try {
    dem::RequireGrains(config);
  } catch (const core::InputError& e) {
    throw core::LocatedIn(e, args.config);
  }
  Plan(config, context);
  auto out = core::OutputFolder::Begin(args.out, context.force, {args.config});
  const dem::GrainsOutcome g = dem::DrawGrains(config, out);
  out.Commit();
  if (context.quiet) return;
  std::cout << fmt::format(
      "{} particles in {} grains ({:.1f} particles a grain, aspect ratio {:.2f}); {} grain bonds, "
      "{} cement "
      "bonds; drawn in {:.3g} s\n",
      g.particles, g.grains, g.particles_per_grain, g.aspect_ratio, g.grain_bonds, g.cement_bonds,
      g.seconds);
  std::cout << "results in " << out.final_path().string() << '\n';
}

void RunStudyCommand(const ConfigArgs& args, int realisations, int threads,
                     const AppContext& context) {
  const auto config = core::LoadConfig<dem::SceneConfig>(args.config);
  if (realisations < 1) {
    throw core::InputError(core::Error{core::Location{"--realisations", 0, 0, ""},
                                       fmt::format("--realisations {}", realisations),
                                       "at least 1 realisation"});
  }
  Plan(config, context, realisations);
  auto out = core::OutputFolder::Begin(args.out, context.force, {args.config});
  auto progress = context.MakeProgress();
  const dem::StudyOutcome s = dem::StudyAndWrite(config, realisations, threads, out, *progress);
  out.Commit();
  if (config.Disc() && s.valid_tests < s.succeeded) {
    std::cerr << fmt::format(
        "rocklab: warning: {} of {} realisations are no valid Brazilian test (their first macro "
        "crack did not "
        "start in the central third); peak_stress_valid_Pa holds the valid ones\n",
        s.succeeded - s.valid_tests, s.succeeded);
  }
  if (context.quiet) return;
  const nlohmann::json& ps = s.results["peak_stress_Pa"];
  const nlohmann::json& fit = s.results["peak_stress_weibull"];
  std::cout << fmt::format("{} of {} realisations ran: peak stress {:.4g} +- {:.3g} MPa",
                           s.succeeded, s.realisations, ps["mean"].get<double>() * 1e-6,
                           ps["std"].get<double>() * 1e-6);
  if (!fit.is_null() && fit["modulus"].is_number()) {
    std::cout << fmt::format(", Weibull modulus {:.3g} ({:.3g}-{:.3g})",
                             fit["modulus"].get<double>(), fit["modulus_interval"][0].get<double>(),
                             fit["modulus_interval"][1].get<double>());
  }
  if (config.Disc())
    std::cout << fmt::format("; first macro crack at the loading contacts in {} of them",
                             s.contact_starts);
  std::cout << "\nresults in " << out.final_path().string() << '\n';
}

}  // namespace

void RegisterDem(CLI::App& app, AppContext& context) {
  CLI::App* dem = app.add_subcommand("dem", "Bonded-particle DEM simulations of the lab tests");
  dem->require_subcommand(1)->fallthrough();
  AddConfigCommand(*dem, "run", "Run a scene (bdt, uct) to its stop rule", "scene file (TOML)",
                   [&context](const ConfigArgs& args) { RunDem(args, context); });
  AddConfigCommand(*dem, "grains", "Draw a scene's grains (no test): grain map, sizes, shapes",
                   "scene file (TOML)",
                   [&context](const ConfigArgs& args) { RunGrains(args, context); });
  static int realisations = 10, threads = 0;
  CLI::App* study = AddConfigCommand(
      *dem, "study", "Run a scene over N seeds: strength scatter, Weibull modulus, crack paths",
      "scene file (TOML)", [&context](const ConfigArgs& args) {
        RunStudyCommand(args, realisations, threads, context);
      });
  study
      ->add_option("--realisations,-n", realisations,
                   "number of seeds (specimen.seed, seed + 1, ...)")
      ->capture_default_str();
  study->add_option("--threads", threads, "runs at a time (0: one per core)")
      ->capture_default_str();
}

}  // namespace rocklab::apps
