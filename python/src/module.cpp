// fragsim._core: the engine for Python (pybind11), through the public headers alone
// (include/fragsim/). The pure-Python layer (python/fragsim/__init__.py) builds on it:
// configurations from dicts, DataFrames, open_study. docs/PYTHON.md describes the API.
//
// Threads: every call that runs the engine releases the GIL, so Python threads can run
// several collisions (or a study beside a collision) at once; the callbacks re-acquire it.
// Units are CGS throughout (cm, g, s, erg), as in the C++ API.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "fragsim/config/config.hpp"
#include "fragsim/output/outputs.hpp"
#include "fragsim/base/params.hpp"
#include "fragsim/io/picture.hpp"
#include "fragsim/base/records.hpp"
#include "fragsim/output/resources.hpp"
#include "fragsim/run/run.hpp"
#include "fragsim/base/snapshot.hpp"
#include "fragsim/study/study.hpp"
#include "fragsim/base/version.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

using namespace fragsim;

/// nlohmann::json to the Python objects json.loads would give (dict keys keep their order).
py::object to_py(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(to_py(e));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_py(it.value());
      return d;
    }
    default: return py::none();  // binary, discarded: not produced by fragsim
  }
}

/// A numpy array holding a copy of `n` values computed by `get(k)`.
template <class T, class F>
py::array_t<T> column(std::size_t n, F get) {
  py::array_t<T> a(static_cast<py::ssize_t>(n));
  T* p = a.mutable_data();
  for (std::size_t k = 0; k < n; ++k) p[k] = static_cast<T>(get(k));
  return a;
}

template <class T>
py::array_t<T> copy_of(const std::vector<T>& v) {
  return column<T>(v.size(), [&v](std::size_t k) { return v[k]; });
}

/// One collision's outcome, owned by Python: the configuration it ran, its result and
/// (when asked for) its final state.
struct RunOutput {
  RunConfig cfg;
  RunResult r;
  std::optional<Snapshot> final_state;
};

/// Thrown through the engine to stop a run whose Python callback raised; the Python
/// exception itself is kept aside and re-raised once the GIL is held again.
struct CallbackRaised {};

/// Runs `fn` with the GIL released; a Python callback made inside it must call
/// `enter()`, which re-acquires the GIL, checks for Ctrl-C and runs its body. An exception
/// of the body (or KeyboardInterrupt) stops the engine and is re-raised to the caller.
class NoGil {
 public:
  template <class Body>
  void enter(Body&& body) {
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      body();
    } catch (py::error_already_set& e) {
      error_ = std::move(e);
      throw CallbackRaised{};
    } catch (...) {
      error_ptr_ = std::current_exception();
      throw CallbackRaised{};
    }
  }
  template <class Fn>
  void run(Fn&& fn) {
    {
      py::gil_scoped_release nogil;
      try {
        fn();
        return;
      } catch (const CallbackRaised&) {
        // fall through: re-raise with the GIL held
      }
    }
    if (error_) throw std::move(*error_);
    if (error_ptr_) std::rethrow_exception(error_ptr_);
    throw std::runtime_error("fragsim: a callback failed");
  }

 private:
  std::optional<py::error_already_set> error_;
  std::exception_ptr error_ptr_;
};

std::shared_ptr<RunOutput> run_collision(const RunConfig& cfg, const py::object& progress, bool keep_final,
                                         double max_polygons, double max_cpu_hours, const std::string& out_dir) {
  auto out = std::make_shared<RunOutput>();
  out->cfg = cfg;
  const bool has_progress = !progress.is_none();
  NoGil guard;
  guard.run([&] {
    ResourceLimits limits;
    limits.max_polygons = max_polygons;
    limits.max_cpu_hours = max_cpu_hours;
    limits.out = out_dir;          // empty: no files, no disk check
    check_resources(cfg, limits);  // as fragsim run: before anything is allocated
    Simulation col(cfg);
    RunHooks hooks;
    // Always hooked, so that Ctrl-C stops a run within about half a second.
    hooks.on_progress = [&](const Progress& p) {
      guard.enter([&] {
        if (has_progress) progress(p);
      });
    };
    if (keep_final) hooks.on_final = [&](const Snapshot& s) { out->final_state = s; };
    out->r = col.run(hooks);
  });
  return out;
}

py::dict fragments_arrays(const RunResult& r) {
  const auto& f = r.fragments;
  const std::size_t n = f.size();
  py::dict d;
  d["rank"] = column<std::int64_t>(n, [](std::size_t k) { return k; });
  d["body"] = column<std::int8_t>(n, [&](std::size_t k) { return f[k].body; });
  d["mass_g"] = column<double>(n, [&](std::size_t k) { return f[k].mass; });
  d["polygons"] = column<std::uint32_t>(n, [&](std::size_t k) { return f[k].polygons; });
  d["vx_cm_s"] = column<double>(n, [&](std::size_t k) { return f[k].vx; });
  d["vy_cm_s"] = column<double>(n, [&](std::size_t k) { return f[k].vy; });
  d["cx_cm"] = column<double>(n, [&](std::size_t k) { return f[k].cx; });
  d["cy_cm"] = column<double>(n, [&](std::size_t k) { return f[k].cy; });
  d["kinetic_erg"] = column<double>(n, [&](std::size_t k) { return f[k].kinetic; });
  d["spin_rad_s"] = column<double>(n, [&](std::size_t k) { return f[k].spin; });
  d["K_rot_erg"] = column<double>(n, [&](std::size_t k) { return f[k].K_rot; });
  d["K_trans_erg"] = column<double>(n, [&](std::size_t k) { return f[k].K_trans(); });
  d["K_internal_erg"] = column<double>(n, [&](std::size_t k) { return f[k].K_internal(); });
  return d;
}

py::dict breaks_arrays(const RunResult& r) {
  const auto& b = r.breaks;
  const std::size_t n = b.size();
  py::dict d;
  d["time_s"] = column<double>(n, [&](std::size_t k) { return b[k].time; });
  d["step"] = column<std::uint64_t>(n, [&](std::size_t k) { return b[k].step; });
  d["beam"] = column<std::uint32_t>(n, [&](std::size_t k) { return b[k].beam; });
  d["i"] = column<std::uint32_t>(n, [&](std::size_t k) { return b[k].i; });
  d["j"] = column<std::uint32_t>(n, [&](std::size_t k) { return b[k].j; });
  d["body"] = column<std::int8_t>(n, [&](std::size_t k) { return b[k].body; });
  d["eps"] = column<double>(n, [&](std::size_t k) { return b[k].eps; });
  d["theta_i_rad"] = column<double>(n, [&](std::size_t k) { return b[k].theta_i; });
  d["theta_j_rad"] = column<double>(n, [&](std::size_t k) { return b[k].theta_j; });
  d["U_erg"] = column<double>(n, [&](std::size_t k) { return b[k].U; });
  d["x_cm"] = column<double>(n, [&](std::size_t k) { return b[k].x; });
  d["y_cm"] = column<double>(n, [&](std::size_t k) { return b[k].y; });
  return d;
}

py::dict energy_arrays(const RunResult& r) {
  const auto& e = r.energy;
  const std::size_t n = e.size();
  py::dict d;
  d["time_s"] = column<double>(n, [&](std::size_t k) { return e[k].time; });
  d["K_erg"] = column<double>(n, [&](std::size_t k) { return e[k].K; });
  d["U_beams_erg"] = column<double>(n, [&](std::size_t k) { return e[k].U_beams; });
  d["U_contacts_erg"] = column<double>(n, [&](std::size_t k) { return e[k].U_contacts; });
  d["E_R_erg"] = column<double>(n, [&](std::size_t k) { return e[k].E_R; });
  d["E_diss_erg"] = column<double>(n, [&](std::size_t k) { return e[k].E_diss; });
  d["E_diss_contact_erg"] = column<double>(n, [&](std::size_t k) { return e[k].E_diss_contact; });
  d["E_diss_relax_erg"] = column<double>(n, [&](std::size_t k) { return e[k].E_diss_relax; });
  d["total_erg"] = column<double>(n, [&](std::size_t k) { return e[k].total(); });
  d["error_erg"] = column<double>(n, [&](std::size_t k) { return e[k].error(); });
  d["rel_error"] = column<double>(n, [&](std::size_t k) { return e[k].rel_error(); });
  d["E_0_erg"] = column<double>(n, [&](std::size_t k) { return e[k].E_0; });
  d["broken"] = column<std::uint32_t>(n, [&](std::size_t k) { return e[k].broken; });
  return d;
}

py::dict snapshot_arrays(const Snapshot& s) {
  py::dict d;
  d["time_s"] = s.time;
  d["vbeg"] = copy_of(s.vbeg);
  d["vx_cm"] = copy_of(s.vx);
  d["vy_cm"] = copy_of(s.vy);
  d["cx_cm"] = copy_of(s.cx);
  d["cy_cm"] = copy_of(s.cy);
  d["ux_cm_s"] = copy_of(s.ux);
  d["uy_cm_s"] = copy_of(s.uy);
  d["omega_rad_s"] = copy_of(s.omega);
  d["body"] = copy_of(s.body);
  d["fragment"] = copy_of(s.fragment);
  d["fragment_size"] = copy_of(s.fragment_size);
  py::array_t<std::uint32_t> beams({static_cast<py::ssize_t>(s.beams.size()), py::ssize_t{2}});
  auto b = beams.mutable_unchecked<2>();
  for (std::size_t k = 0; k < s.beams.size(); ++k) {
    b(static_cast<py::ssize_t>(k), 0) = s.beams[k].first;
    b(static_cast<py::ssize_t>(k), 1) = s.beams[k].second;
  }
  d["beams"] = beams;
  return d;
}

void write_outputs(const RunOutput& o, const fs::path& dir, bool pictures) {
  // The order of fragsim run: the data first, the summary (which says the run is
  // complete) after them, the pictures last.
  fs::create_directories(dir);
  write_energy_csv(dir / "energy.csv", o.r);
  write_breaks_csv(dir / "breaks.csv", o.r);
  write_summary(dir / "summary.json", run_summary(o.cfg, o.r));
  if (pictures && o.final_state) write_final_pictures(dir, o.cfg, *o.final_state);
}

py::dict study_result_dict(const StudyResult& s) {
  py::dict d;
  d["dir"] = s.dir;
  d["db"] = s.db;
  d["report_dir"] = s.report_dir;
  d["E_s_calibration_erg"] = s.E_s_calibration;
  d["events_run"] = s.events_run;
  d["events_skipped"] = s.events_skipped;
  d["events_failed"] = s.events_failed;
  d["first_failure"] = s.first_failure;
  d["analysis"] = to_py(analysis_json(s.analysis));
  return d;
}

py::dict run_study_binding(const std::string& study_file, const std::string& preset, const std::string& out_dir,
                           int jobs, bool new_study, bool report, double max_polygons, double max_cpu_hours,
                           const py::object& progress, const py::object& note) {
  StudyRequest req;
  req.study_file = study_file;
  req.preset = preset;
  req.out_dir = out_dir;
  req.jobs = jobs;
  req.new_study = new_study;
  req.report = report;
  req.limits.max_polygons = max_polygons;
  req.limits.max_cpu_hours = max_cpu_hours;
  NoGil guard;
  const bool has_progress = !progress.is_none(), has_note = !note.is_none();
  // Hooked even without a Python callback, so that Ctrl-C stops the study between events.
  req.on_progress = [&](const StudyProgress& p) {
    guard.enter([&] {
      if (has_progress) progress(p);
    });
  };
  req.on_note = [&](const std::string& line) {
    guard.enter([&] {
      if (has_note) note(line);
    });
  };
  StudyResult res;
  guard.run([&] { res = run_study_folder(req); });
  return study_result_dict(res);
}

/// Config and the functions that make one.
void bind_config(py::module_& m) {
  py::class_<RunConfig>(m, "Config",
                        "A checked run configuration (sections lattice, material, collision, run; README.md lists "
                        "every key with its unit). Make one with fragsim.config().")
      .def("to_dict", [](const RunConfig& c) { return to_py(config_to_json(c)); },
           "Every key, after defaults, as a nested dict {section: {key: value}}.")
      .def("to_toml", &config_to_toml, "The configuration as TOML text (what fragsim run reads).")
      .def("with_overrides",
           [](const RunConfig& c, const std::vector<std::string>& overrides) {
             RunConfig n = c;
             apply_overrides(n, overrides);
             return n;
           },
           py::arg("overrides"),
           "A copy with \"section.key=value\" overrides applied (values in TOML syntax), checked as the CLI's --set.")
      .def("validate", [](const RunConfig& c) { validate(c); }, "Raises ConfigError if a key is out of range.")
      .def("estimate", [](const RunConfig& c) {
             const ResourceEstimate e = estimate_resources(c);
             py::dict d;
             d["polygons"] = e.polygons;
             d["memory_bytes"] = e.memory;
             d["dt_s"] = e.dt;
             d["t_cap_s"] = e.t_cap;
             d["steps"] = e.steps;
             d["cpu_seconds"] = e.cpu_seconds;
             return d;
           },
           "What a run of this configuration costs at most (to its time cap), estimated without running it.")
      .def("__eq__", [](const RunConfig& a, const RunConfig& b) { return config_to_toml(a) == config_to_toml(b); })
      .def("__copy__", [](const RunConfig& c) { return c; })
      .def("__deepcopy__", [](const RunConfig& c, const py::dict&) { return c; })
      .def(py::pickle([](const RunConfig& c) { return config_to_toml(c); },
                      [](const std::string& text) { return parse_config(text, "<pickle>"); }));

  m.def("default_config", [] { return RunConfig{}; }, "Every key at its default.");
  m.def("load_config", [](const fs::path& p) { return load_config(p); }, py::arg("path"),
        "Reads a configuration file (TOML), checked as fragsim run checks it.");
  m.def("parse_config", [](const std::string& text, const std::string& origin) { return parse_config(text, origin); },
        py::arg("text"), py::arg("origin") = "<string>", "Parses TOML text; `origin` names it in messages.");
  m.def("config_reference_markdown", &config_reference_markdown, "The configuration reference (markdown table).");
}

/// One collision: its progress, its outcome, and run().
void bind_run(py::module_& m) {
  py::class_<Progress>(m, "Progress", "Progress of a running collision, passed to run(progress=...).")
      .def_readonly("time", &Progress::time, "simulated time (unit: s)")
      .def_readonly("t_cap", &Progress::t_cap, "cap on simulated time (unit: s)")
      .def_readonly("earliest_end", &Progress::earliest_end, "last break + t_quiet: the run cannot end before (unit: s)")
      .def_readonly("steps", &Progress::steps)
      .def_readonly("broken", &Progress::broken, "beams broken so far")
      .def_readonly("phase", &Progress::phase, "1 = collision, 2 = relaxation")
      .def_readonly("wall", &Progress::wall, "wall time so far (unit: s)")
      .def_readonly("steps_per_second", &Progress::steps_per_second)
      .def("__repr__", [](const Progress& p) {
        return "Progress(time=" + std::to_string(p.time) + ", t_cap=" + std::to_string(p.t_cap) +
               ", steps=" + std::to_string(p.steps) + ", broken=" + std::to_string(p.broken) +
               ", phase=" + std::to_string(p.phase) + ")";
      });

  py::class_<RunOutput, std::shared_ptr<RunOutput>>(m, "RunOutput", "The outcome of one collision (see fragsim.Result).")
      .def_property_readonly("config", [](const RunOutput& o) { return o.cfg; })
      .def("summary", [](const RunOutput& o, bool wall) { return to_py(run_summary(o.cfg, o.r, wall)); },
           py::arg("include_wall_time") = true, "run_summary: what summary.json holds, as a dict.")
      .def("fragments", [](const RunOutput& o) { return fragments_arrays(o.r); })
      .def("breaks", [](const RunOutput& o) { return breaks_arrays(o.r); })
      .def("energy", [](const RunOutput& o) { return energy_arrays(o.r); })
      .def("final", [](const RunOutput& o) -> py::object {
        if (!o.final_state) return py::none();
        return snapshot_arrays(*o.final_state);
      })
      .def("write", [](const RunOutput& o, const fs::path& dir, bool pictures) {
             py::gil_scoped_release nogil;
             write_outputs(o, dir, pictures);
           },
           py::arg("dir"), py::arg("pictures") = true,
           "Writes energy.csv, breaks.csv, summary.json (and final.svg, final.png) into dir, as fragsim run.")
      .def_property_readonly("total_mass_g", [](const RunOutput& o) { return o.r.M_A + o.r.M_B; })
      .def_property_readonly("E_0_erg", [](const RunOutput& o) { return o.r.E_0; })
      .def_property_readonly("E_R_erg", [](const RunOutput& o) { return o.r.E_R; })
      .def_property_readonly("wall_s", [](const RunOutput& o) { return o.r.wall; });

  m.def("describe",
        [](const RunConfig& cfg) {
          py::dict d;
          std::unique_ptr<Simulation> col;
          {
            py::gil_scoped_release nogil;
            col = std::make_unique<Simulation>(cfg);
          }
          d["polygons_A"] = col->polygons_of(0);
          d["polygons_B"] = col->polygons_of(1);
          d["N_c"] = col->N_c();
          d["M_tot_g"] = col->total_mass();
          d["E_0_erg"] = col->E_0();
          d["dt_s"] = col->dt();
          d["dt_estimate_s"] = col->dt_estimate();
          d["wave_time_s"] = col->wave_time();
          d["t_quiet_s"] = col->t_quiet();
          d["t_1_s"] = col->t_1();
          d["t_cap_s"] = col->t_cap();
          d["gamma_per_s"] = col->gamma();
          {
            py::gil_scoped_release nogil;
            col.reset();
          }
          return d;
        },
        py::arg("config"), "Sets a collision up without running it: its derived quantities (CGS).");
  m.def("check_resources",
        [](const RunConfig& cfg, double max_polygons, double max_cpu_hours, const std::string& out_dir) {
          ResourceLimits limits;
          limits.max_polygons = max_polygons;
          limits.max_cpu_hours = max_cpu_hours;
          limits.out = out_dir;
          check_resources(cfg, limits);
        },
        py::arg("config"), py::arg("max_polygons") = 0.0, py::arg("max_cpu_hours") = 0.0, py::arg("out_dir") = "",
        "Raises ConfigError when a run would not fit this machine (memory, CPU time, disk), as fragsim run.");
  m.def("run", &run_collision, py::arg("config"), py::arg("progress") = py::none(), py::arg("keep_final") = true,
        py::arg("max_polygons") = 0.0, py::arg("max_cpu_hours") = 0.0, py::arg("out_dir") = "",
        "Runs one collision with the GIL released; progress(Progress) is called about twice a second.");
}

/// Studies: run or resume one, analyse a store.
void bind_study(py::module_& m) {
  py::class_<StudyProgress>(m, "StudyProgress", "Progress of one stage of a study, passed to run_study(progress=...).")
      .def_readonly("stage", &StudyProgress::stage, "\"calibration\", \"threshold\", \"events\", \"pictures\"")
      .def_readonly("done", &StudyProgress::done)
      .def_readonly("total", &StudyProgress::total)
      .def_readonly("failed", &StudyProgress::failed)
      .def_readonly("skipped", &StudyProgress::skipped)
      .def_readonly("wall", &StudyProgress::wall, "time in this stage (unit: s)")
      .def_readonly("per_minute", &StudyProgress::per_minute, "tasks finished per minute (unit: 1/min)")
      .def_readonly("eta_seconds", &StudyProgress::eta_seconds, "estimated time left in this stage (unit: s)")
      .def("__repr__", [](const StudyProgress& p) {
        return "StudyProgress(stage='" + p.stage + "', done=" + std::to_string(p.done) + ", total=" +
               std::to_string(p.total) + ", failed=" + std::to_string(p.failed) + ", skipped=" +
               std::to_string(p.skipped) + ")";
      });
  m.def("run_study", &run_study_binding, py::arg("study_file"), py::arg("preset"), py::arg("out_dir"),
        py::arg("jobs") = 0, py::arg("new_study") = false, py::arg("report") = true, py::arg("max_polygons") = 0.0,
        py::arg("max_cpu_hours") = 0.0, py::arg("progress") = py::none(), py::arg("note") = py::none(),
        "Runs or resumes a study in its folder with the GIL released (run_study_folder).");
  m.def("study_preset_names", &study_preset_names);
  m.def("analyze_study_store", [](const fs::path& db, const fs::path& report_dir, double bins) {
          nlohmann::json j;
          {
            py::gil_scoped_release nogil;
            j = analysis_json(analyze_study_store(db, report_dir, bins));
          }
          return to_py(j);
        },
        py::arg("db"), py::arg("report_dir"), py::arg("bins_per_decade") = 5.0,
        "Analyses a study's store into report_dir/data (analysis.json and CSV); returns analysis.json.");
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "fragsim's engine (C++); use the package fragsim, which builds on it. Units: CGS (cm, g, s, erg).";
  m.attr("__version__") = std::string(code_version());

  // Bad input (configuration, study file, paths): ValueError, like the CLI's exit status 2.
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);
  // A run that blew up after it started (NaN, runaway energy).
  py::register_exception<SimulationError>(m, "SimulationError", PyExc_RuntimeError);
  // A results store that cannot be used as asked (another study, corrupt, locked).
  py::register_exception<StoreError>(m, "StoreError", PyExc_RuntimeError);

  bind_config(m);
  bind_run(m);
  bind_study(m);
}
