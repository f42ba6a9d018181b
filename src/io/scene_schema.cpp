#include "io/scene_schema.hpp"

namespace chute {

namespace {
using K = KeyType;
const double kInf = 1e300;

std::vector<KeySpec> make_schema() {
  return {
      // ---- the run ----
      {"name", K::String, "\"\"", 0, 0, "", "Label of the scene (defaults to the file name)"},
      {"seed", K::Integer, "1", 0, 2147483647, "", "Seed of every random choice (base, grains)"},
      {"initial_state", K::String, "\"\"", 0, 0, "",
       "Start from this state file (.h5 ChuteLab state or LAMMPS data file) instead of building"},
      // ---- box ----
      {"box.lx", K::Number, "25.3", 4.0, 1e4, "d", "Box length along the flow (x), periodic"},
      {"box.ly", K::Number, "20.0", 4.0, 1e4, "d", "Box width (y), periodic"},
      {"box.h", K::Number, "20.0", 0.0, 500.0, "d",
       "Nominal flow height H = N d² / (lx ly): sets the number N of flowing grains"},
      // ---- grains ----
      {"grains.d_min", K::Number, "0.9", 0.5, 1.0, "d", "Smallest diameter (uniform distribution)"},
      {"grains.d_max", K::Number, "1.1", 1.0, 1.5, "d", "Largest diameter; mean mass is 1"},
      // ---- contact law ----
      {"contact.k_n", K::Number, "5.6e6", 1.0, 1e10, "mg/d", "Normal stiffness (k0 = 5.6e6)"},
      {"contact.kt_over_kn", K::Number, "0.2857142857142857", 0.0, 10.0, "",
       "Tangential stiffness as a fraction of k_n (paper: 2/7)"},
      {"contact.e_n", K::Number, "0.88", 0.01, 1.0, "",
       "Normal restitution targeted by the damping (restitution damping)"},
      {"contact.damping", K::String, "\"restitution\"", 0, 0, "",
       "restitution: every pair rebounds with e_n; per_mass: γ_n per unit effective mass "
       "(LAMMPS gran/hooke); none: elastic",
       {"restitution", "per_mass", "none"}},
      {"contact.gamma_n", K::Number, "0.0", 0.0, 1e8, "sqrt(g/d)",
       "γ_n per unit effective mass (per_mass damping only; 0 = derive from e_n for the mean "
       "pair)"},
      {"contact.gamma_t", K::Number, "0.0", 0.0, 1e8, "sqrt(g/d)",
       "Tangential damping per unit effective mass (paper: 0)"},
      {"contact.mu", K::Number, "0.5", 0.0, 100.0, "", "Grain–grain friction coefficient"},
      // ---- time step ----
      {"time.n_c", K::Number, "0", 0.0, 1e6, "",
       "Steps per contact time: dt = t_c / n_c (t_c of a mean pair); 0 = 50 unless time.dt is "
       "given"},
      {"time.dt", K::Number, "0.0", 0.0, 1.0, "sqrt(d/g)",
       "Time step given directly (0 = derive from n_c; give one of the two)"},
      // ---- bumpy base ----
      {"base.depth", K::Number, "3.0", 0.5, 20.0, "d",
       "Keep grains whose centre lies within this depth below the packing's top layer"},
      {"base.pack_height", K::Number, "7.0", 2.0, 50.0, "d",
       "Height of the static packing poured at θ = 0 to cut the base from"},
      {"base.k_n", K::Number, "2e4", 1.0, 1e10, "mg/d", "Stiffness used while pouring the packing"},
      {"base.e_n", K::Number, "0.3", 0.01, 1.0, "", "Restitution while pouring (settles fast)"},
      {"base.mu", K::Number, "0.5", 0.0, 100.0, "", "Friction while pouring"},
      {"base.settle_ke", K::Number, "1e-6", 0.0, 1.0, "mgd",
       "Pouring ends when the kinetic energy per grain falls below this"},
      {"base.max_time", K::Number, "200.0", 1.0, 1e5, "sqrt(d/g)", "Longest pouring time"},
      {"base.cache", K::Bool, "true", 0, 0, "", "Reuse a base built before for the same inputs"},
      {"base.cache_dir", K::String, "\"\"", 0, 0, "",
       "Where bases are cached (default: $XDG_CACHE_HOME/chutelab or ~/.cache/chutelab)"},
      // ---- flow and protocol ----
      {"flow.theta_deg", K::Number, "24.0", 0.0, 89.0, "deg", "Final inclination θ"},
      {"protocol.erase_theta_deg", K::Number, "40.0", 0.0, 89.0, "deg",
       "Inclination of the first stage, which erases the initial state"},
      {"protocol.erase_duration", K::Number, "20.0", 0.0, 1e6, "sqrt(d/g)",
       "Duration of the erase stage"},
      {"protocol.relax_duration", K::Number, "100.0", 0.0, 1e7, "sqrt(d/g)",
       "Time at θ before measuring (relaxation to the steady state)"},
      {"protocol.measure_duration", K::Number, "100.0", 0.0, 1e7, "sqrt(d/g)",
       "Time at θ during which observers measure"},
      {"stage[].name", K::String, "\"stage\"", 0, 0, "", "Custom stage: its name"},
      {"stage[].theta_deg", K::Number, "24.0", 0.0, 89.0, "deg", "Custom stage: inclination"},
      {"stage[].duration", K::Number, "10.0", 0.0, 1e7, "sqrt(d/g)",
       "Custom stage: duration (the longest, for end conditions)"},
      {"stage[].measure", K::Bool, "false", 0, 0, "", "Custom stage: observers measure in it"},
      {"stage[].until", K::String, "\"duration\"", 0, 0, "",
       "Custom stage: end condition: the full duration, or earlier once the flow is arrested "
       "or steady, or once the averages have converged (profiles.converge_tol); relaxed: steady by "
       "the trend test (regime.trend_*) or arrested; measured: converged or arrested; decided: arrested "
       "for good or a sustained flow (regime.flow_*)",
       {"duration", "arrested", "steady", "converged", "relaxed", "measured", "decided"}},
      {"stage[].min_duration", K::Number, "0.0", 0.0, 1e7, "sqrt(d/g)",
       "Custom stage: its end condition is not judged before this time in the stage", {}, false},
      // ---- neighbour lists ----
      {"neighbor.skin", K::Number, "0.2", 0.01, 2.0, "d", "Verlet skin"},
      {"neighbor.sort", K::Bool, "true", 0, 0, "", "Sort grains by cell at each rebuild"},
      // ---- profiles, time series and flow regime (src/measure, docs/measurements.md) ----
      {"profiles.enabled", K::Bool, "true", 0, 0, "",
       "Measure depth profiles in the measuring stages (profiles.h5, profiles.csv)"},
      {"profiles.interval", K::Number, "0.2", 0.0, 1e4, "sqrt(d/g)",
       "Time between profile samples (rounded to whole steps, at least one)", {}, true},
      {"profiles.bin_width", K::Number, "0.25", 0.01, 10.0, "d", "Width of the depth bins"},
      {"profiles.below", K::Number, "1.5", 0.0, 20.0, "d",
       "How far under the base surface (z = 0) the bins reach; things lower count in the lowest bin"},
      {"profiles.z_max", K::Number, "0.0", 0.0, 1e5, "d",
       "Highest height binned (0 = 2 box.h + 20): grains flying higher are left out of the profiles"},
      {"profiles.blocks", K::Integer, "16", 2, 4096, "",
       "Blocks of the jackknife error estimate (between blocks and 2 blocks are kept)"},
      {"profiles.block_time", K::Number, "2.0", 0.0, 1e6, "sqrt(d/g)",
       "Shortest block of the error estimate: blocks shorter than the flow's correlation time "
       "give errors that are too small"},
      {"profiles.wait_steady", K::Bool, "true", 0, 0, "",
       "In a steady run, average only from the steady onset found in the time series (not when "
       "profiles.converge_tol > 0: an adaptive measurement averages the window its stopping rule judged)"},
      {"profiles.converge_tol", K::Number, "0.0", 0.0, 1.0, "",
       "End measuring stages early once every depth average has this relative error (0 = never)"},
      {"profiles.hist_bins", K::Integer, "10", 0, 1000, "",
       "Classes of the |F_t| / (mu |F_n|) histogram per bin (0 = none)"},
      {"profiles.smooth", K::Number, "1.0", 0.0, 100.0, "d",
       "Moving-average width for the flow height, the T maximum and the shear rate"},
      {"profiles.bulk_lo", K::Number, "0.2", 0.0, 1.0, "",
       "Bulk region: from this quantile of the flowing grains' volume ..."},
      {"profiles.bulk_hi", K::Number, "0.8", 0.0, 1.0, "", "... to this one"},
      {"profiles.surface_fraction", K::Number, "0.5", 0.01, 1.0, "",
       "H_measured: height where the smoothed phi falls below this fraction of phi_bulk"},
      {"profiles.tmax_search", K::Number, "0.5", 0.01, 1.0, "",
       "The T maximum near the base is searched in [0, tmax_search H_measured]"},
      {"profiles.bagnold_height", K::String, "\"measured\"", 0, 0, "",
       "H used in the Bagnold fit (paper Eq. 2)", {"measured", "nominal"}},
      {"timeseries.interval", K::Number, "0.5", 0.0, 1e4, "sqrt(d/g)",
       "Time between rows of the time series (timeseries.csv), over the whole run", {}, true},
      {"regime.window", K::Number, "100.0", 0.0, 1e7, "sqrt(d/g)",
       "Trailing window over which the regime is judged (all of the interval if shorter)", {}, true},
      {"regime.drift_tol", K::Number, "0.02", 0.0, 10.0, "",
       "Steady: relative change of V_x between the window's halves at most this; more: accelerating"},
      {"regime.ke_drift_tol", K::Number, "0.06", 0.0, 10.0, "",
       "Steady: relative change of the kinetic energy between the halves at most this"},
      {"regime.ke_arrest", K::Number, "1e-4", 0.0, 1e6, "m g d",
       "Arrested: mean kinetic energy per flowing grain over the last arrest_time below this"},
      {"regime.arrest_time", K::Number, "2.0", 0.0, 1e6, "sqrt(d/g)",
       "Time over which the kinetic energy is averaged for the arrest test"},
      {"regime.arrest_decay_window", K::Number, "20.0", 0.0, 1e6, "sqrt(d/g)",
       "until = \"relaxed\": arrest counts only when the kinetic energy has not risen over this window (not a pause)", {}, false},
      {"regime.flow_window", K::Number, "100.0", 1.0, 1e7, "sqrt(d/g)",
       "until = \"decided\": a flow is sustained once its kinetic energy over this trailing window is steady or rising", {}, false},
      {"regime.flow_tol", K::Number, "0.05", 0.0, 10.0, "",
       "until = \"decided\": the kinetic energy may fall at most this fraction per trend_horizon for a sustained flow", {}, false},
      {"regime.flow_ke", K::Number, "1e-3", 0.0, 1e6, "m g d",
       "until = \"decided\": a sustained flow has more kinetic energy per flowing grain than this", {}, false},
      {"regime.trend_window", K::Number, "150.0", 1.0, 1e7, "sqrt(d/g)",
       "until = \"relaxed\": trailing window of the trend test (measure/steady_trend.hpp)", {}, false},
      {"regime.trend_window_max", K::Number, "0.0", 0.0, 1e7, "sqrt(d/g)",
       "until = \"relaxed\": while noise leaves the trend undecided, the window doubles up to this (0 or <= trend_window: fixed)", {}, false},
      {"regime.trend_block", K::Number, "10.0", 0.01, 1e6, "sqrt(d/g)",
       "Trend test: length of the blocks whose means are fitted (longer than the correlation time)", {}, false},
      {"regime.trend_horizon", K::Number, "150.0", 0.0, 1e7, "sqrt(d/g)",
       "Trend test: the longest relaxation time assumed; slope x horizon is the distance to the plateau", {}, false},
      {"regime.trend_tol", K::Number, "0.01", 0.0, 10.0, "",
       "Trend test: relaxed when (|slope| + z err) x horizon is at most this fraction of the mean V_x (KE: twice)", {}, false},
      {"regime.trend_z", K::Number, "2.0", 0.0, 10.0, "",
       "Trend test: standard errors of the slope added to it before comparing", {}, false},
      // ---- output ----
      {"output.progress_interval", K::Number, "5.0", 0.1, 3600.0, "s",
       "Wall seconds between progress lines when output is not a terminal"},
      {"output.final_state", K::Bool, "true", 0, 0, "", "Write final_state.h5"},
      {"output.plots", K::Bool, "true", 0, 0, "",
       "Draw plots/profiles.png and plots/timeseries.png when the run ends (as `chutelab plot` does)"},
      // ---- output: ParaView files and pictures (render/) ----
      {"output.vtk_interval", K::Number, "0.0", 0.0, 1e7, "sqrt(d/g)",
       "Simulated time between ParaView frames (vtk/grains_NNNNNN.vtu, vtk/contacts_NNNNNN.vtp, "
       "run.pvd); 0 = none"},
      {"output.vtk_from", K::Number, "0.0", 0.0, 1e9, "sqrt(d/g)",
       "Simulated time from which ParaView frames are written"},
      {"output.vtk_until", K::Number, "0.0", 0.0, 1e9, "sqrt(d/g)",
       "Simulated time after which no ParaView frame is written (0 = until the end)"},
      {"output.vtk_grains", K::Bool, "true", 0, 0, "", "Write the grains file of each frame"},
      {"output.vtk_contacts", K::Bool, "true", 0, 0, "", "Write the contact-network file of each frame"},
      {"output.vtk_compressor", K::String, "\"zlib\"", 0, 0, "",
       "Compression of the VTK files (lz4: faster, larger)", {"zlib", "lz4", "none"}},
      {"output.snapshot_interval", K::Number, "0.0", 0.0, 1e7, "sqrt(d/g)",
       "Simulated time between PNG pictures (images/<color>_NNNNNN.png); 0 = none"},
      {"output.snapshot_color", K::String, "\"sliding\"", 0, 0, "",
       "Colouring of the pictures", {"sliding", "coordination", "velocity"}},
      {"output.snapshot_width", K::Integer, "1600", 16, 8192, "px", "Picture width"},
      {"output.snapshot_height", K::Integer, "1200", 16, 8192, "px", "Picture height"},
      // ---- health checks ----
      {"health.interval", K::Number, "0.5", 1e-6, 1e6, "sqrt(d/g)",
       "Time between health checks (NaN, overlaps, escapes, energy balance)"},
      {"health.max_overlap", K::Number, "0.1", 1e-6, 1.0, "d",
       "Largest overlap allowed before the run stops (grains too soft or dt too large)"},
      {"health.overlap_rule", K::Number, "0.01", 0.0, 1.0, "d",
       "Rule of thumb for the mean overlap: reported as health.overlap_rule_ok"},
      {"health.below_base", K::Number, "1.0", 0.0, 100.0, "d",
       "How far below the base surface a flowing grain centre may go before the run stops"},
      {"health.max_height", K::Number, "1000.0", 1.0, 1e7, "d",
       "How far above the base surface a grain may go before the run stops"},
      // ---- checkpoints (docs/reliability.md) ----
      {"checkpoint.interval", K::Number, "50.0", 0.0, 1e7, "sqrt(d/g)",
       "Simulated time between checkpoints in <run>/checkpoints/ (0 = only when interrupted "
       "by SIGINT / SIGTERM)"},
      {"checkpoint.keep", K::Integer, "3", 1, 1000, "", "Newest checkpoints kept; older ones are deleted"},
  };
}
}  // namespace

const std::vector<KeySpec>& scene_schema() {
  static const std::vector<KeySpec> s = make_schema();
  return s;
}

const KeySpec* find_key(const std::string& path) {
  for (const auto& k : scene_schema())
    if (k.path == path) return &k;
  return nullptr;
}

std::string type_name(KeyType t) {
  switch (t) {
    case KeyType::Number: return "number";
    case KeyType::Integer: return "integer";
    case KeyType::Bool: return "boolean";
    case KeyType::String: return "string";
  }
  return "?";
}

}  // namespace chute
