// A program that embeds the fragsim engine through its public headers alone
// (include/fragsim/): it builds a collision from a configuration file and overrides,
// runs it with a progress callback, reads the result and writes the run's files.
//
//   embed CONFIG.toml OUT_DIR [section.key=value ...]
//
// The tests build it against include/ only and run it (Example.EmbedRunsACollision).
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "fragsim/config/config.hpp"
#include "fragsim/output/outputs.hpp"
#include "fragsim/run/run.hpp"
#include "fragsim/base/version.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s CONFIG.toml OUT_DIR [section.key=value ...]\n", argv[0]);
    return 2;
  }
  try {
    fragsim::RunConfig cfg = fragsim::load_config(argv[1]);
    fragsim::apply_overrides(cfg, std::vector<std::string>(argv + 3, argv + argc));

    fragsim::Simulation collision(cfg);  // checks the set-up; throws ConfigError
    std::printf("fragsim %s: %u polygons, %u beams, E_0 = %.4e erg\n",
                std::string(fragsim::code_version()).c_str(), collision.polygons(), collision.N_c(), collision.E_0());

    fragsim::RunHooks hooks;
    int reports = 0;
    hooks.on_progress = [&reports](const fragsim::Progress& p) {
      ++reports;
      std::printf("  t = %.3e s of at most %.3e s, %u beams broken\n", p.time, p.t_cap, p.broken);
    };
    const fragsim::RunResult r = collision.run(hooks);

    double fragment_mass = 0.0;
    for (const fragsim::Fragment& f : r.fragments) fragment_mass += f.mass;
    std::printf("ended by \"%s\" at t = %.4e s: E_R / E_0 = %.4f, %u beams broken, %zu fragments, "
                "largest %.4g g of %.4g g; fragment masses sum to %.6g g; %d progress reports\n",
                r.end.rule.c_str(), r.t_sim, r.E_R / r.E_0, r.broken_A + r.broken_B, r.fragments.size(),
                r.fragments.empty() ? 0.0 : r.fragments.front().mass, r.M_A + r.M_B, fragment_mass, reports);

    const std::filesystem::path out(argv[2]);
    std::filesystem::create_directories(out);
    fragsim::write_energy_csv(out / "energy.csv", r);
    fragsim::write_breaks_csv(out / "breaks.csv", r);
    fragsim::write_summary(out / "summary.json", fragsim::run_summary(cfg, r));
    std::printf("wrote %s\n", (out / "summary.json").string().c_str());
    return 0;
  } catch (const fragsim::ConfigError& e) {
    std::fprintf(stderr, "embed: bad configuration: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "embed: %s\n", e.what());
    return 1;
  }
}
