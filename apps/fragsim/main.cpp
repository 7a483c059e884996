// fragsim: the command line. A thin layer over the library: parse, check, run, write.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <csignal>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

// The public API alone (include/fragsim/): the build gives this file no other include root.
#include "fragsim/io/checkpoint.hpp"
#include "fragsim/config/config.hpp"
#include "fragsim/output/outputs.hpp"
#include "fragsim/analysis/percolation.hpp"
#include "fragsim/io/picture.hpp"
#include "fragsim/report/report.hpp"
#include "fragsim/output/resources.hpp"
#include "fragsim/run/run.hpp"
#include "fragsim/io/particles.hpp"
#include "fragsim/base/snapshot.hpp"
#include "fragsim/study/study.hpp"
#include "fragsim/base/version.hpp"
#include "fragsim/io/viewer.hpp"
#include "fragsim/io/vtk.hpp"

namespace fs = std::filesystem;
using namespace fragsim;

namespace {

constexpr int kExitRuntime = 1;   // I/O or other failure while running
constexpr int kExitBadInput = 2;  // configuration, arguments, output folder
constexpr int kExitBlowUp = 3;    // the simulation blew up

/// Creates (or, with force, reuses) the output folder and proves it is writable,
/// before any simulation starts.
void prepare_output_dir(const fs::path& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw ConfigError("--out " + dir.string() + " exists and is not a folder. Choose another path.");
    }
    if (!force && !fs::is_empty(dir, ec)) {
      throw ConfigError("--out " + dir.string() +
                        " already exists and holds files; fragsim does not overwrite results. Choose another "
                        "folder, or add --force to overwrite the files of a run there.");
    }
  } else if (!fs::create_directories(dir, ec) || ec) {
    throw ConfigError("--out " + dir.string() + " cannot be created: " + ec.message() +
                      ". Choose a folder you can write to.");
  }
  const fs::path probe = dir / ".fragsim-write-test";
  {
    std::ofstream t(probe);
    if (!t || !(t << "ok")) {
      throw ConfigError("--out " + dir.string() + " is not writable. Choose a folder you can write to.");
    }
  }
  fs::remove(probe, ec);
}

std::string human_seconds(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);  // whole seconds first, so 119.7 s reads "2 min 00 s"
  char buf[64];
  if (t < 60) {
    std::snprintf(buf, sizeof buf, "%ld s", t);
  } else if (t < 3600) {
    std::snprintf(buf, sizeof buf, "%ld min %02ld s", t / 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld h %02ld min", t / 3600, (t / 60) % 60);
  }
  return buf;
}

/// Progress on a terminal: one line redrawn in place. In a pipe or under CI: a line
/// every ten seconds.
class ProgressPrinter {
 public:
  ProgressPrinter(std::size_t polygons, bool quiet)
      : polygons_(polygons), quiet_(quiet), tty_(isatty(STDERR_FILENO) && !std::getenv("CI")) {}
  void operator()(const Progress& p) {
    if (quiet_) return;
    if (!tty_ && p.wall - last_line_ < 10.0) return;
    last_line_ = p.wall;
    const double per_sim_s = p.wall / std::max(p.time, 1e-300);
    const double eta_min = std::max(0.0, p.earliest_end - p.time) * per_sim_s;
    const double eta_cap = std::max(0.0, p.t_cap - p.time) * per_sim_s;
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "t = %.3e s (cap %.3e s) | %s | step %llu | broken %u | %.2e polygon-steps/s | ETA >= %s (cap %s)",
                  p.time, p.t_cap, p.phase == 1 ? "collision" : "relaxation", static_cast<unsigned long long>(p.steps), p.broken,
                  p.steps_per_second * static_cast<double>(polygons_), human_seconds(eta_min).c_str(),
                  human_seconds(eta_cap).c_str());
    if (tty_) {
      std::fprintf(stderr, "\r\033[K%s", buf);
    } else {
      std::fprintf(stderr, "%s\n", buf);
    }
    std::fflush(stderr);
    drew_ = true;
  }
  void finish() const {
    if (tty_ && drew_) std::fprintf(stderr, "\n");
  }

 private:
  std::size_t polygons_;
  bool quiet_;
  bool tty_;
  bool drew_ = false;
  double last_line_ = -1e300;
};

std::string slurp_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// fragsim run --resume DIR: the folder's configuration and, if there is one, its checkpoint,
/// refused when it belongs to another code version or configuration.
RunConfig resume_config(const fs::path& dir, std::optional<RunCheckpoint>& ck, std::string& config_text) {
  const fs::path cfg_file = dir / "config.toml";
  if (!fs::is_regular_file(cfg_file))
    throw ConfigError("--resume " + dir.string() + ": there is no config.toml in that folder, so it is not the folder "
                      "of a fragsim run (or of a version before 0.1.0+checkpoints). Give the --out folder of a run.");
  config_text = slurp_text(cfg_file);
  RunConfig cfg = load_config(cfg_file);
  const fs::path ck_file = dir / "checkpoint.bin";
  if (!fs::exists(ck_file)) return cfg;  // killed before its first checkpoint: start again
  try {
    ck = read_checkpoint(ck_file);
  } catch (const std::runtime_error& e) {
    throw ConfigError(std::string(e.what()) + ". Delete " + ck_file.string() + " to run again from the start.");
  }
  if (ck->code_version != code_version())
    throw ConfigError("--resume " + dir.string() + ": the checkpoint was written by fragsim " + ck->code_version +
                      ", this is fragsim " + std::string(code_version()) +
                      "; a run continues only with the build that started it (results would differ). Resume with "
                      "that build, or delete " + ck_file.string() + " to run again from the start.");
  if (ck->config_toml != config_text)
    throw ConfigError("--resume " + dir.string() + ": config.toml has changed since the checkpoint was written; a "
                      "run continues only with its own configuration. Restore config.toml, or start a new run with "
                      "fragsim run " + cfg_file.string() + " --out NEW_DIR.");
  return cfg;
}

int cmd_run(const std::string& config_path, const std::vector<std::string>& overrides, std::string out_dir,
            bool force, bool quiet, ResourceLimits limits, const std::string& resume_dir) {
  RunConfig cfg;
  std::optional<RunCheckpoint> ck;
  std::string config_text;
  if (!resume_dir.empty()) {
    if (!config_path.empty() || !overrides.empty() || !out_dir.empty())
      throw ConfigError("--resume DIR takes no CONFIG, --set or --out: the folder holds its configuration "
                        "(DIR/config.toml) and is the output folder. Run fragsim run --resume DIR alone.");
    out_dir = resume_dir;
    if (fs::exists(fs::path(resume_dir) / "summary.json") && !fs::exists(fs::path(resume_dir) / "checkpoint.bin")) {
      std::printf("the run in %s is complete (summary.json is there): nothing to resume\n", resume_dir.c_str());
      return 0;
    }
    cfg = resume_config(resume_dir, ck, config_text);
    remove_stale_temporaries(resume_dir);  // half-written files of the killed run
  } else {
    if (config_path.empty())
      throw ConfigError("fragsim run needs a CONFIG file (TOML), or --resume DIR to continue a run. Example: "
                        "fragsim run examples/reference.toml --out runs/ref");
    cfg = load_config(config_path);
    apply_overrides(cfg, overrides);
    if (out_dir.empty()) out_dir = (fs::path("runs") / fs::path(config_path).stem()).string();
  }
  const fs::path dir(out_dir);
  limits.out = dir;
  check_resources(cfg, limits);  // before the folder is made or anything allocated
  if (resume_dir.empty()) {
    prepare_output_dir(dir, force);
    // The configuration first, so that a run killed at any moment can be resumed from its folder.
    config_text = config_to_toml(cfg);
    write_run_config(dir, config_text);
  }

  Simulation col(cfg);
  if (!quiet) {
    std::fprintf(stderr,
                 "fragsim %s: %s, %u polygons (A %u, B %u), %u beams that can break, dt = %.3e s (estimate %.3e s), "
                 "E_0 = %.4e erg\n",
                 std::string(code_version()).c_str(), cfg.setup.kind.c_str(), col.polygons(), col.polygons_of(0),
                 col.polygons_of(1),
                 col.N_c(), col.dt(), col.dt_estimate(), col.E_0());
  }
  ProgressPrinter progress(col.polygons(), quiet);
  // With snapshots: per snapshot the polygons, the beams (and the walls) for ParaView
  // (states.pvd, vtk/), the polygons and beams for OVITO (particles/), and frames.bin and
  // viewer.html (docs/VIEWER.md); docs/OUTPUTS.md.
  std::vector<PvdEntry> vtk_files;
  std::size_t n_snapshots = 0;
  FramesRecorder frames;
  if (cfg.run.snapshots > 0) {
    fs::create_directories(dir / "vtk");
    fs::create_directories(dir / "particles");
  }
  // The walls are drawn across a square that holds both bodies and their flight.
  const double wall_extent = 8.0 * (cfg.collision.R_A + cfg.collision.radius_B());
  auto write_state = [&](const Snapshot& s, const std::string& tag) {
    // The final polygons keep the name vtk/final.vtp of earlier versions.
    const std::string state = tag == "final" ? "vtk/final.vtp" : "vtk/state_" + tag + ".vtp";
    const std::string beams = "vtk/beams_" + tag + ".vtp";
    write_vtp(s, dir / state);
    write_beams_vtp(s, dir / beams);
    vtk_files.push_back({s.time, 0, state});
    vtk_files.push_back({s.time, 1, beams});
    if (!s.walls.empty()) {
      if (!fs::exists(dir / "vtk/walls.vtp")) {  // immovable: one file, drawn about the first state's centre
        double mx = 0.0, my = 0.0;
        for (std::size_t k = 0; k < s.size(); ++k) {
          mx += s.cx[k];
          my += s.cy[k];
        }
        const double inv = s.size() > 0 ? 1.0 / static_cast<double>(s.size()) : 0.0;
        write_walls_vtp(s, mx * inv, my * inv, wall_extent, dir / "vtk/walls.vtp");
      }
      vtk_files.push_back({s.time, 2, "vtk/walls.vtp"});
    }
    write_extxyz(s, s.step, dir / ("particles/particles_" + tag + ".xyz"));
    write_bonds_dump(s, s.step, dir / ("particles/bonds_" + tag + ".dump"));
  };
  RunHooks hooks;
  hooks.on_progress = [&](const Progress& p) { progress(p); };
  hooks.on_snapshot = [&](const Snapshot& s) {
    char tag[32];
    std::snprintf(tag, sizeof tag, "%05zu", n_snapshots++);
    write_state(s, tag);
    frames.add(s);
  };
  std::optional<Snapshot> final_state;
  hooks.on_final = [&](const Snapshot& s) { final_state = s; };
  hooks.checkpoint_every = static_cast<std::uint64_t>(cfg.run.checkpoint_every);
  hooks.on_checkpoint = [&](const std::string& image) {
    write_checkpoint(dir / "checkpoint.bin", RunCheckpoint{std::string(code_version()), config_text, image,
                                                           n_snapshots, vtk_files, frames.state()});
  };
  if (ck) {
    n_snapshots = ck->snapshots;
    vtk_files = ck->vtk_files;
    frames.restore(ck->frames_image);
    if (!quiet) std::fprintf(stderr, "resuming %s from its checkpoint\n", dir.string().c_str());
  }
  RunResult r = col.run(hooks, ck ? &ck->run_image : nullptr);
  progress.finish();
  // The data first, the summary (which says the run is complete) after them, the pictures
  // last: a full disk costs pictures before results. Each file appears whole or not at all.
  write_energy_csv(dir / "energy.csv", r);
  write_breaks_csv(dir / "breaks.csv", r);
  if (final_state && cfg.run.snapshots > 0) write_state(*final_state, "final");
  if (!vtk_files.empty()) write_pvd(vtk_files, dir / "states.pvd");
  std::string frames_bytes;
  FramesMeta frames_meta;
  if (frames.size() > 0) {
    if (final_state && final_state->time > frames.frames().frames.back().time) frames.add(*final_state);
    frames_meta = {run_title(cfg), cfg.collision.R_A, cfg.collision.radius_B(),
                   cfg.collision.v0, r.wave_time, std::string(code_version())};
    frames_bytes = frames.encode(r.energy, frames_meta);
    write_frames(dir / "frames.bin", frames_bytes);
  }
  write_summary(dir / "summary.json", run_summary(cfg, r));
  if (final_state) write_final_pictures(dir, cfg, *final_state);
  if (!frames_bytes.empty()) write_viewer_html(dir / "viewer.html", frames_bytes, frames_meta.title);
  std::error_code ec;
  fs::remove(dir / "checkpoint.bin", ec);  // the run is complete: nothing left to resume
  if (!quiet) {
    const double broken = r.broken_A + r.broken_B;
    std::printf("ended by %s after %.4e s simulated (%.1f wave crossings 2R/c), %llu steps, %.1f s wall\n",
                r.end.rule == "relaxed"  ? "relaxation (quiet, stored energy small)"
                : r.end.rule == "quiet" ? "the quiet rule"
                                        : "the time cap",
                r.t_sim, r.t_sim / r.wave_time, static_cast<unsigned long long>(r.steps), r.wall);
    if (r.relax == "damped")
      std::printf("collision phase ended at %.4e s by %s: E_R = %.4e erg, %u broken, %u fragments; %u breaks after\n",
                  r.phase1.time, r.phase1.rule.c_str(), r.phase1.E_R, r.phase1.broken, r.phase1.fragments,
                  r.breaks_phase2);
    // The beams that can break, as on the first line (a rigid projectile's beams cannot).
    const unsigned all_beams = r.N_c_A + r.N_c_B;
    char unbreakable[96] = "";
    if (all_beams != r.N_c_breakable)
      std::snprintf(unbreakable, sizeof unbreakable, " (%u beams in all: the rigid projectile's %u do not break)", all_beams,
                    all_beams - r.N_c_breakable);
    std::printf("E_0 = %.4e erg, E_R = %.4e erg (eps_R = %.4f), broken beams %g of the %u that can break%s, E_R per "
                "break = %.4e erg\n",
                r.E_0, r.E_R, r.E_R / r.E_0, broken, r.N_c_breakable, unbreakable, broken > 0 ? r.E_R / broken : 0.0);
    std::printf("fragments %zu, largest %.1f g of %.1f g; ledger error %.2e of E_0 (max %.2e)\n", r.fragments.size(),
                r.fragments.empty() ? 0.0 : r.fragments[0].mass, r.M_A + r.M_B,
                std::fabs(r.final_energy.error()) / r.E_0, r.max_rel_error);
    if (r.wall_impulse_x != 0.0 || r.wall_impulse_y != 0.0)
      std::printf("impulse given to the wall (%.4e, %.4e) g cm/s\n", r.wall_impulse_x, r.wall_impulse_y);
    std::printf("wrote %s/{summary.json, energy.csv, breaks.csv, final.svg, final.png%s}\n", dir.string().c_str(),
                vtk_files.empty() ? "" : ", states.pvd, vtk/, particles/, frames.bin, viewer.html");
  }
  return 0;
}


int cmd_analyze(const std::string& db, std::string out_dir, bool quiet, bool draw, double bins_per_decade) {
  if (out_dir.empty()) out_dir = (fs::path(db).parent_path() / "report").string();
  const StudyAnalysis a = analyze_study_store(db, out_dir, bins_per_decade);
  if (!quiet) std::fputs(analysis_summary(a).c_str(), stdout);
  if (draw) {
    write_report(out_dir, fs::path(db).parent_path() / "pictures");
    if (!quiet) std::printf("report: %s\n", (fs::absolute(out_dir) / "index.html").string().c_str());
  } else if (!quiet) {
    std::printf("analysis in %s/data (analysis.json and the CSV of every figure)\n", out_dir.c_str());
  }
  return 0;
}

/// STUDY.md section 7: bond percolation through the same analysis, next to the exact values.
int cmd_percolation(int L, int realisations, std::uint64_t seed) {
  std::fprintf(stderr, "bond percolation: L = %d, %zu values of p, %d realisations each...\n", L,
               percolation_check_p().size(), realisations);
  const PercolationCheck c = percolation_check(L, realisations, seed);
  std::printf("quantity        measured            exact\n");
  for (const PercolationCheckRow& r : c.rows) {
    if (r.exact) {
      std::printf("%-10s %10.4f +- %-8.4f exact %8.4f   (%+.1f sigma)\n", r.name.c_str(), r.measured, r.error,
                  r.reference, (r.measured - r.reference) / r.error);
    } else {
      std::printf("%-10s %10.4f +- %-8.4f gap scaling %.4f\n", r.name.c_str(), r.measured, r.error, r.reference);
    }
  }
  std::printf("Finite L biases beta, gamma and the moment slopes low; see tests/analysis/test_percolation.cpp.\n");
  return 0;
}

/// Ctrl-C during a study: every stored event is complete (one transaction each, or per batch), so
/// stopping at once loses only the events in flight. Say so, and how to go on.
extern "C" void on_study_interrupt(int) {
  static const char msg[] =
      "\nfragsim: interrupted. Every event already stored is kept; run the same command again to resume.\n";
  const ssize_t ignored = write(STDERR_FILENO, msg, sizeof msg - 1);
  (void)ignored;
  _exit(130);
}

/// The study's progress line: rewritten in place on a terminal, else one line every 10 s
/// and at each new stage.
std::function<void(const StudyProgress&)> study_progress_printer(bool quiet) {
  const bool tty = isatty(STDERR_FILENO) && !std::getenv("CI");
  return [quiet, tty, last_line = -1e300, last_stage = std::string()](const StudyProgress& p) mutable {
    if (quiet) return;
    const bool finished = p.done + p.failed == p.total;
    if (!tty && !finished && p.wall - last_line < 10.0 && p.stage == last_stage) return;
    last_line = p.wall;
    last_stage = p.stage;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%-11s %zu/%zu done, %zu failed | %.1f per minute | ETA %s", p.stage.c_str(),
                  p.done, p.total, p.failed, p.per_minute, human_seconds(p.eta_seconds).c_str());
    if (tty) {
      std::fprintf(stderr, "\r\033[K%s%s", buf, finished ? "\n" : "");
    } else {
      std::fprintf(stderr, "%s\n", buf);
    }
  };
}

int cmd_study(StudyRequest rq, bool quiet, int rank) {
  if (rank > 0) {  // an MPI worker: compute what rank 0 hands out
    serve_study(rq);
    return 0;
  }
  rq.on_progress = study_progress_printer(quiet);
  if (!quiet) rq.on_note = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  std::signal(SIGINT, on_study_interrupt);
  std::signal(SIGTERM, on_study_interrupt);
  const StudyResult o = run_study_folder(rq);
  if (!quiet) {
    std::printf("E_s (calibration) = %.4e erg; events run %zu, already stored %zu, failed %zu\n", o.E_s_calibration,
                o.events_run, o.events_skipped, o.events_failed);
    if (!o.first_failure.empty()) std::printf("first failure: %s\n", o.first_failure.c_str());
    std::printf("results in %s\n", o.db.string().c_str());
    std::fputs(analysis_summary(o.analysis).c_str(), stdout);
  }
  std::printf("report: %s\n", (fs::absolute(o.report_dir) / "index.html").string().c_str());
  return o.events_failed > 0 ? kExitRuntime : 0;
}


/// Every rank leaves MPI the same way, whatever path main takes.
struct MpiSession {
  int rank;
  MpiSession(int* argc, char*** argv) : rank(mpi_init(argc, argv)) {}
  ~MpiSession() { mpi_finish(); }
};

/// Everything the command line sets, and the subcommands it chose.
struct Cli {
  std::string config_path, out_dir;          // run
  std::string resume_dir;                    // run --resume
  std::vector<std::string> overrides;
  bool force = false, quiet = false;
  ResourceLimits limits;                     // run and study
  std::string study_path, preset, study_out; // study
  int jobs = 0;
  int plan_ranks = 0;                        // study --plan N (0: run the study)
  bool new_study = false;
  std::string db_path, analyze_out;          // analyze and report
  double bins_per_decade = 5.0;             // analyze_study_store's default
  bool reference_man = false;               // config-reference --man
  int perc_L = 128, perc_n = 100;            // percolation
  std::uint64_t perc_seed = 1;
  MovieOptions movie;                        // movie
  CLI::App* movie_cmd = nullptr;
  CLI::App *run = nullptr, *study = nullptr, *analyze = nullptr, *report = nullptr, *perc = nullptr,
           *defaults = nullptr, *reference = nullptr;
};

void add_limits(CLI::App* cmd, ResourceLimits& limits) {
  cmd->add_option("--max-polygons", limits.max_polygons,
                  "allow runs of up to N polygons (default: what fits half of this machine's memory)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-cpu-hours", limits.max_cpu_hours,
                  "allow runs estimated at up to H CPU hours to their time cap (default 720)")
      ->check(CLI::PositiveNumber);
}

/// The examples at the end of a command's --help (and of its man page, made from --help).
void add_examples(CLI::App* cmd, const char* text) { cmd->footer(std::string("\nExamples:\n") + text); }

void add_run_command(CLI::App& app, Cli& c) {
  c.run = app.add_subcommand("run", "Run one collision of two discs (or, with setup.kind, a disc on a wall, an explosion, a projectile) and write its results to --out.");
  c.run->add_option("CONFIG", c.config_path, "configuration file (TOML); every key: fragsim-config(5), fragsim config-reference")
      ->check(CLI::ExistingFile);
  c.run->add_option("--resume", c.resume_dir,
                    "continue the run in DIR from its last checkpoint (run.checkpoint_every), or from the start "
                    "if it has none; no CONFIG: DIR holds it")
      ->type_name("DIR")
      ->check(CLI::ExistingDirectory);
  c.run->add_option("--set", c.overrides, "override a key: --set collision.v0=800 (repeatable)");
  c.run->add_option("--out", c.out_dir, "output folder (default runs/<config name>); must not hold files")
      ->type_name("DIR");
  c.run->add_flag("--force", c.force, "write into an output folder that already holds files");
  add_limits(c.run, c.limits);
  c.run->add_flag("-q,--quiet", c.quiet, "no progress, no summary on the terminal");
  add_examples(c.run,
               "  fragsim run examples/reference.toml --out runs/ref\n"
               "      the reference collision: two R = 20 cm discs at v0 = 1500 cm/s (a few minutes)\n"
               "  fragsim run examples/reference.toml --set collision.R_A=8 --set collision.v0=2500 --out runs/small\n"
               "      a smaller, faster collision (seconds)\n"
               "  fragsim run examples/reference.toml --set collision.R_B=10 --set collision.b=12 --out runs/oblique\n"
               "      an off-centre collision of unequal discs\n"
               "  fragsim run examples/reference.toml --set setup.kind=wall --set collision.R_A=10 --out runs/wall\n"
               "      a disc on a rigid wall; also setup.kind=explosion and projectile (docs/EXPERIMENTS.md)\n"
               "  fragsim run examples/reference.toml --set run.snapshots=4 --out runs/watch\n"
               "      also frames.bin, viewer.html (open it in a browser), VTK and OVITO files; then: fragsim movie runs/watch\n"
               "  fragsim run --resume runs/ref\n"
               "      continue a killed run from its last checkpoint (run.checkpoint_every), to the same results\n"
               "  fragsim defaults > my.toml      every key at its default, to edit\n");
}

void add_study_command(CLI::App& app, Cli& c) {
  c.study = app.add_subcommand(
      "study", "Run a damage-to-fragmentation study (docs/STUDY.md): calibration, threshold, the grid of events, its refinement ([study.refine]).\n"
               "Resumable: run the same command again and it continues where it stopped.");
  c.study->add_option("STUDY", c.study_path, "study file (TOML): a [study] section plus material, lattice, run");
  c.study->add_option("--preset", c.preset, "a built-in study instead of a file: quick (minutes), sizes (R = 10-30 cm, about 8 CPU hours: 4 hours on 2 cores), critical (R = 20, 30, 40 cm, the sizes grid refined at 0.02 around the transition with 10 events per point: days), sensitivity (R = 15 cm, 12 model variants, about 45 min), offcentre (R_A = 15 cm, b / (R_A + R_B) = 0-0.75), unequal (R_A = 15 cm, R_B / R_A = 0.25-1) or paper (hours)");
  c.study->add_option("-j,--jobs", c.jobs, "events run in parallel (default: every core)")->check(CLI::NonNegativeNumber);
  c.study->add_option("--out", c.study_out, "study folder (default studies/<name>): results.db, pictures/, report/")
      ->type_name("DIR");
  c.study->add_flag("--new-study", c.new_study,
                    "start a new store in DIR; an existing DIR/results.db is kept, renamed results-<time>.db");
  c.study->add_flag("-q,--quiet", c.quiet, "no progress, no summary");
  c.study->add_option("--plan", c.plan_ranks,
                      "run nothing: print the CPU hours, the wall time on N ranks (1: this machine's -j), the memory "
                      "per rank and the store's size, from the cost model refined by the events the store holds "
                      "(docs/CLUSTER.md)")
      ->type_name("N");
  add_limits(c.study, c.limits);
  add_examples(c.study,
               "  fragsim study --preset quick\n"
               "      the quick study (minutes): studies/quick/results.db and studies/quick/report/index.html\n"
               "  fragsim study --preset sizes -j 2 --out studies/sizes\n"
               "      R = 10-30 cm; stop it at any time and run the same command again to resume\n"
               "  mpirun -n 9 fragsim study my_study.toml --out studies/mine\n"
               "      a study file on 8 MPI workers (rank 0 writes the store)\n"
               "  fragsim study --preset critical --plan 64 --out studies/critical\n"
               "      what the rest of the critical study costs on 64 ranks (nothing runs)\n");
}

void add_analysis_commands(CLI::App& app, Cli& c) {
  c.analyze = app.add_subcommand("analyze", "Analyse a study's results store (docs/STUDY.md sections 2-5) into CSV and JSON.");
  c.analyze->add_option("DB", c.db_path, "the study's results.db")->required()->check(CLI::ExistingFile);
  c.analyze->add_option("--out", c.analyze_out, "report folder (default: report/ beside DB); data/ goes inside")
      ->type_name("DIR");
  c.analyze->add_flag("-q,--quiet", c.quiet, "print nothing");
  c.analyze->add_option("--bins-per-decade", c.bins_per_decade,
                        "bins per decade of mass of F(m) (default 5; 8-10 suit R = 20-30 cm)")
      ->check(CLI::Range(1.0, 50.0));
  add_examples(c.analyze,
               "  fragsim analyze studies/quick/results.db\n"
               "      studies/quick/report/data/analysis.json and the CSV of every figure\n"
               "  fragsim analyze studies/sizes/results.db --bins-per-decade 8 --out /tmp/sizes-8\n"
               "      the same store with finer mass bins, elsewhere (safe while the study runs)\n");

  c.perc = app.add_subcommand("percolation",
                              "Bond percolation on L x L lattices through the study's analysis (docs/STUDY.md 7):\n"
                              "the exponents it recovers next to the exact 2-d values.");
  c.perc->add_option("-L,--size", c.perc_L, "lattice side (sites)")->check(CLI::Range(8, 4096));
  c.perc->add_option("-n,--realisations", c.perc_n, "realisations per value of p")->check(CLI::Range(2, 100000));
  c.perc->add_option("--seed", c.perc_seed, "seed");
  add_examples(c.perc,
               "  fragsim percolation              L = 128, 100 realisations per p (about a minute)\n"
               "  fragsim percolation -L 256 -n 400 --seed 2\n");

  c.report = app.add_subcommand("report", "Analyse a study's results store and draw its report (figures, index.html).");
  c.report->add_option("DB", c.db_path, "the study's results.db")->required()->check(CLI::ExistingFile);
  c.report->add_option("--out", c.analyze_out, "report folder (default: report/ beside DB)")->type_name("DIR");
  c.report->add_flag("-q,--quiet", c.quiet, "print nothing but errors");
  c.report->add_option("--bins-per-decade", c.bins_per_decade, "bins per decade of mass of F(m) (default 5)")
      ->check(CLI::Range(1.0, 50.0));
  add_examples(c.report,
               "  fragsim report studies/quick/results.db\n"
               "      re-analyse and redraw studies/quick/report/ (index.html, figNN_*.svg|png, figNN_*.gp)\n");
}

void add_movie_command(CLI::App& app, Cli& c) {
  MovieOptions& m = c.movie;
  c.movie_cmd = app.add_subcommand("movie", "Make a movie (MP4, H.264) of a run made with --set run.snapshots=N,\n"
                                            "from its frames.bin; without ffmpeg on PATH, a folder of PNG frames.");
  c.movie_cmd->add_option("RUN_DIR", m.run_dir, "the --out folder of the run")->required()->type_name("DIR");
  c.movie_cmd->add_option("--out", m.out, "the movie (default RUN_DIR/movie.mp4)")->type_name("FILE");
  c.movie_cmd->add_option("--fps", m.fps, "frames per second of the movie (default 12)");
  c.movie_cmd->add_option("--width", m.width_px, "picture width in px (default 1280; rounded up to even)");
  c.movie_cmd->add_option("--color", m.color, "colour the polygons by fragment (default) or by speed")
      ->type_name("fragment|speed");
  c.movie_cmd->add_flag("--force", m.force, "replace an existing movie");
  c.movie_cmd->add_flag("-q,--quiet", m.quiet, "no progress, no summary");
  add_examples(c.movie_cmd,
               "  fragsim run examples/reference.toml --set run.snapshots=4 --out runs/watch\n"
               "  fragsim movie runs/watch                      runs/watch/movie.mp4\n"
               "  fragsim movie runs/watch --color speed --fps 24 --out speed.mp4\n");
}

int cmd_movie(const MovieOptions& m) {
  const MovieResult res = make_movie(m);
  if (!m.quiet)
    std::printf("wrote %s (%zu frames, %d x %d px%s)\n", res.path.string().c_str(), res.frames, res.width, res.height,
                res.mp4 ? ", H.264" : ", PNG: ffmpeg was not found");
  return 0;
}

/// Runs the chosen subcommand; each kind of failure has its own message and exit status.
int dispatch(const Cli& c, int rank) {
  try {
    if (*c.run) return cmd_run(c.config_path, c.overrides, c.out_dir, c.force, c.quiet, c.limits, c.resume_dir);
    if (*c.study) {
      StudyRequest rq;
      rq.study_file = c.study_path;
      rq.preset = c.preset;
      rq.out_dir = c.study_out;
      rq.jobs = c.jobs;
      rq.new_study = c.new_study;
      rq.limits = c.limits;
      if (c.plan_ranks != 0 || c.study->count("--plan") > 0) {
        if (rank > 0) return 0;
        std::fputs(plan_text(plan_study(rq, c.plan_ranks)).c_str(), stdout);
        return 0;
      }
      return cmd_study(rq, c.quiet, rank);
    }
    if (rank > 0) return 0;  // only studies use the other ranks
    if (*c.analyze) return cmd_analyze(c.db_path, c.analyze_out, c.quiet, false, c.bins_per_decade);
    if (*c.report) return cmd_analyze(c.db_path, c.analyze_out, c.quiet, true, c.bins_per_decade);
    if (*c.perc) return cmd_percolation(c.perc_L, c.perc_n, c.perc_seed);
    if (*c.movie_cmd) return cmd_movie(c.movie);
    if (*c.defaults) {
      std::cout << config_to_toml(RunConfig{});
      return 0;
    }
    if (*c.reference) {
      std::cout << (c.reference_man ? config_reference_man(std::string(code_version())) : config_reference_markdown());
      return 0;
    }
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "fragsim: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const StoreError& e) {
    std::fprintf(stderr, "\nfragsim: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const SimulationError& e) {
    std::fprintf(stderr, "\nfragsim: error: %s\n", e.what());
    return kExitBlowUp;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nfragsim: error: %s\n", e.what());
    return kExitRuntime;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  MpiSession mpi(&argc, &argv);
  CLI::App app{
      "fragsim: impact fracture and fragmentation of brittle discs (the 2-d discrete element model of Kun and "
      "Herrmann).\n\nStart with:\n"
      "  fragsim run examples/reference.toml --out runs/reference   one collision (summary.json, final.png)\n"
      "  fragsim study --preset quick                                 the quick study, ending in a report\n"
      "  fragsim defaults                                             every key with its default\n"
      "  fragsim COMMAND --help                                       a command's options and examples\n"};
  app.set_version_flag("--version", std::string("fragsim ") + std::string(code_version()));
  app.require_subcommand(1);
  Cli c;
  add_run_command(app, c);
  add_study_command(app, c);
  add_analysis_commands(app, c);
  add_movie_command(app, c);
  c.defaults = app.add_subcommand("defaults", "Print a configuration with every key at its default.");
  add_examples(c.defaults, "  fragsim defaults > my.toml && fragsim run my.toml --out runs/mine\n");
  c.reference = app.add_subcommand("config-reference", "Print the configuration reference (markdown, or the man page fragsim-config(5)).");
  c.reference->add_flag("--man", c.reference_man, "print it as the man page fragsim-config(5) (roff)");
  add_examples(c.reference, "  fragsim config-reference | less    every key: type, unit, default, range, meaning\n"
                            "  fragsim config-reference --man | man -l -    the same as a man page (installed: man 5 fragsim-config)\n");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version end the program with success; every usage error (an unknown
    // option, a missing or unreadable file, a value out of range) exits 2, as bad input does.
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  return dispatch(c, mpi.rank);
}
