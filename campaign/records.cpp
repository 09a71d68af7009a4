#include "campaign/records.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "campaign/output.h"
#include "core/io/table_io.h"
#include "core/rock/material.h"

namespace rockcut {

nlohmann::ordered_json pass_json(const PassResult& p, int dim) {
  nlohmann::ordered_json j;
  j["pass"] = p.pass;
  j["doc_mm"] = p.doc * 1e3;
  j["offset_mm"] = p.y_offset * 1e3;
  // 2D: the area of the 1 m thick slice the forces act on (doc x 1000 mm).
  j["ac_mm2"] = p.ac * 1e6;
  j["ac_nominal_mm2"] = p.ac_nominal * 1e6;
  j["ac_convention"] =
      "ac_mm2: exact projection of the cutter below the rock left by earlier passes; "
      "e_mpa, s_mpa on it; e_nominal_mpa on the sharp cutter's closed form (the study's "
      "convention)";
  nlohmann::ordered_json faces;
  for (const auto& [n, v] : p.ac_per_face) faces[n] = v * 1e6;
  j["ac_per_face_mm2"] = faces;
  if (p.ac_bookkeeping.face + p.ac_bookkeeping.chamfer > 0.0) {
    j["ac_bookkeeping_face_mm2"] = p.ac_bookkeeping.face * 1e6;
    j["ac_bookkeeping_chamfer_mm2"] = p.ac_bookkeeping.chamfer * 1e6;
  }
  j["mean_doc_mm"] = p.mean_doc * 1e3;
  j["e_mpa"] = p.metrics.e * 1e-6;
  j["s_mpa"] = p.metrics.s * 1e-6;
  j["m"] = p.metrics.m;
  j["e_nominal_mpa"] = p.e_nominal * 1e-6;
  j["s_nominal_mpa"] = p.s_nominal * 1e-6;
  j["ft_mean_n"] = p.metrics.ft_mean;
  j["ft_std_n"] = p.metrics.ft_std;
  j["ft_max_n"] = p.metrics.ft_max;
  j["fn_mean_n"] = p.metrics.fn_mean;
  j["fn_std_n"] = p.metrics.fn_std;
  j["fn_max_n"] = p.metrics.fn_max;
  j["fl_mean_n"] = p.metrics.fl_mean;
  j["fl_std_n"] = p.metrics.fl_std;
  // The steady window's own uncertainty (batch means, core/cutting/cut_signal.h): null when the
  // window is too short to batch.
  const WindowPrecision& q = p.metrics.precision;
  j["e_ci95_pct"] = finite_or_null(q.e_pct);
  j["m_ci95_pct"] = finite_or_null(q.m_pct);
  j["ft_ci95_n"] = finite_or_null(q.ft_half);
  j["fn_ci95_n"] = finite_or_null(q.fn_half);
  j["ft_drift_pct"] = finite_or_null(q.ft_drift_pct);
  j["ft_drift_ci95_pct"] = finite_or_null(q.ft_drift_half_pct);
  j["steady_state"] = !std::isfinite(q.ft_drift_half_pct) ? "unknown"
                      : q.drifting()                      ? "drifting"
                                                          : "steady";
  j["precision_batches"] = {{"batches", q.batches}, {"samples_per_batch", q.batch_size}};
  // Where the pass stopped and why: "precision" (the target reached) or "end of block".
  j["stopped_by"] = p.stopped_by;
  j["cut_to_mm"] = p.cut_to * 1e3;
  if (!p.stop_note.empty()) j["stop_note"] = p.stop_note;
  if (dim == 2) {
    j["ft_mean_n_per_cm"] = p.metrics.ft_mean / 100.0;
    j["fn_mean_n_per_cm"] = p.metrics.fn_mean / 100.0;
  }
  j["cracks_tension"] = p.cracks_tension;
  j["cracks_shear"] = p.cracks_shear;
  j["cracks_penetration"] = p.cracks_penetration;
  j["cracks_per_mm"] = p.cracks_per_mm;
  j["engagement_mm"] = p.engagement * 1e3;
  j["steady_window_mm"] = {p.window.x_begin * 1e3, p.window.x_end * 1e3};
  j["steady_window_found"] = p.window.found;
  j["steady_window_method"] = p.window.method;
  if (!p.window.note.empty()) j["steady_window_note"] = p.window.note;
  j["steps"] = p.steps;
  j["neighbour_rebuilds"] = p.neighbour_rebuilds;
  // J for the 3D cutter, J per metre of thickness in 2D (as the forces per unit thickness).
  j["cutter_work_j"] = finite_or_null(p.cutter_work);
  j["damping_energy_j"] = finite_or_null(p.damping_energy);
  j["damping_share"] = p.cutter_work > 0.0 ? finite_or_null(p.damping_energy / p.cutter_work)
                                           : nlohmann::ordered_json(nullptr);
  j["wall_s"] = p.wall_s;
  if (!p.thread_timing.empty()) {
    j["thread_timing"] = nlohmann::ordered_json::array();
    for (const ThreadTiming& t : p.thread_timing)
      j["thread_timing"].push_back(
          {{"threads", t.threads},
           {"steps", t.steps},
           {"wall_s", t.wall_s},
           {"ms_per_step", t.steps > 0 ? finite_or_null(1e3 * t.wall_s / t.steps)
                                       : nlohmann::ordered_json(nullptr)}});
  }
  return j;
}

nlohmann::ordered_json cut_record(const CutJob& job, const CutResult& r) {
  nlohmann::ordered_json j;
  j["dim"] = r.dim;
  j["material"] = job.material.name;
  j["cutter"] = job.cutter.shape;
  j["edge"] = job.cutter.edge;
  j["back_rake_deg"] = job.cutter.back_rake_deg;
  j["side_rake_deg"] = job.cutter.side_rake_deg;
  j["velocity_m_s"] = job.velocity;
  j["confinement_mpa"] = job.confinement * 1e-6;
  j["fidelity"] = r.fidelity;
  j["setup"] = cut_setup_name(job.setup);
  j["cutter_normal_stiffness_n_per_m"] = job.material.cutter_normal_stiffness;
  j["cutter_friction"] = job.material.cutter_friction;
  j["confinement_interval_steps"] = effective_confinement_interval(job);
  j["confinement_loads"] = job.confinement_loads;
  if (job.confinement_loads == "compacted") j["debris_contact_gap"] = job.debris_contact_gap;
  if (job.confinement_loads == "permeable-pile-centres")
    j["pile_edge_mm"] = effective_pile_edge(job) * 1e3;
  j["cutter_mud"] = job.cutter_mud;
  j["precision_target_pct"] = job.precision.pct;
  if (job.precision.pct > 0.0) j["min_steady_mm"] = job.precision.min_steady_travel * 1e3;
  j["cutting_damping"] = job.material.cutting_damping >= 0.0 ? job.material.cutting_damping
                                                             : job.material.local_damping;
  // The first pass's results at the top level; every pass under "passes".
  const nlohmann::ordered_json first = pass_json(r.passes.front(), r.dim);
  for (const auto& [k, v] : first.items()) j[k] = v;
  j["particles"] = r.particles;
  j["bonds"] = r.bonds;
  j["block_mm"] = {r.block_length * 1e3, r.block_width * 1e3, r.block_height * 1e3};
  j["cut_length_mm"] = r.cut_length * 1e3;
  j["dt_s"] = r.dt;
  j["steps"] = r.steps;
  j["confinement_steps"] = r.confinement_steps;
  j["cracks_confinement"] = r.cracks_confinement;
  j["balls_escaped"] = r.balls_escaped;
  j["debris_cleared"] = r.debris_cleared;
  j["threads"] = r.threads;
  j["wall_s"] = r.wall_s;
  j["specimen_key"] = r.specimen_key;
  nlohmann::ordered_json passes = nlohmann::ordered_json::array();
  for (const PassResult& p : r.passes) passes.push_back(pass_json(p, r.dim));
  j["passes"] = passes;
  return j;
}

nlohmann::ordered_json write_cut_files(const CutJob& job, const CutResult& r,
                                       const std::string& dir) {
  std::filesystem::create_directories(dir);
  nlohmann::ordered_json files = nlohmann::ordered_json::array();
  for (const PassResult& p : r.passes) {
    Table t = p.signals;
    t.attributes["material"] = job.material.name;
    t.attributes["confinement_mpa"] = fmt::format("{}", job.confinement * 1e-6);
    t.attributes["doc_mm"] = fmt::format("{}", p.doc * 1e3);
    t.attributes["steady_window_mm"] =
        fmt::format("{} {}", p.window.x_begin * 1e3, p.window.x_end * 1e3);
    const std::string base = fmt::format("{}/pass{}", dir, p.pass);
    write_hdf5(t, base + "_signals.h5");
    write_csv(t, base + "_signals.csv");
    PlotSpec plot;
    plot.title = fmt::format("pass {}: DOC {:g} mm, p {:g} MPa, E {:.0f} MPa", p.pass, p.doc * 1e3,
                             job.confinement * 1e-6, p.metrics.e * 1e-6);
    plot.x_label = "cutter position (mm)";
    plot.y_label = r.dim == 2 ? "force per m of thickness (N)" : "force (N)";
    plot.series = {{"x", r.dim == 2 ? "ft_smoothed" : "ft", "Ft (tangential)"},
                   {"x", r.dim == 2 ? "fn_smoothed" : "fn", "Fn (normal)"}};
    plot.y2_label = "cracks";
    plot.series_y2 = {{"x", "cracks_tension", "tension cracks"},
                      {"x", "cracks_shear", "shear cracks"}};
    nlohmann::ordered_json pf;
    pf["signals"] = base + "_signals.h5";
    pf["signals_csv"] = base + "_signals.csv";
    if (write_plot(t, plot, base + "_forces.png")) pf["plot"] = base + "_forces.png";
    files.push_back(pf);
  }
  return files;
}

nlohmann::ordered_json lab_record(const LabResult& r, const Material& m) {
  nlohmann::ordered_json j;
  j["test"] = r.test;
  j["material"] = m.name;
  j["dim"] = m.dim;
  j["sigma3_mpa"] = r.sigma3 * 1e-6;
  j["peak_stress_mpa"] = r.peak_stress * 1e-6;
  j["peak_deviatoric_mpa"] = r.peak_deviatoric * 1e-6;
  j["strain_at_peak"] = r.strain_at_peak;
  j["young_modulus_gpa"] = r.young_modulus * 1e-9;
  j["poisson_ratio"] = r.poisson_ratio;
  j["behaviour"] = r.behaviour;
  j["termination"] = r.termination;
  j["cracks_tension"] = r.cracks_tension;
  j["cracks_shear"] = r.cracks_shear;
  j["cracks_seating"] = r.cracks_tension_seating + r.cracks_shear_seating;
  j["particles"] = r.particles;
  j["bonds"] = r.bonds;
  j["porosity"] = r.porosity;
  j["size_mm"] = r.size * 1e3;
  j["strain_rate_per_s"] = r.strain_rate;
  j["dt_s"] = r.dt;
  j["steps"] = r.steps;
  j["threads"] = r.threads;
  j["wall_s"] = r.wall_s;
  j["specimen_key"] = r.specimen_key;
  return j;
}

nlohmann::ordered_json write_lab_files(const LabResult& r, const std::string& dir) {
  std::filesystem::create_directories(dir);
  Table t = r.curve;
  t.attributes["test"] = r.test;
  t.attributes["sigma3_mpa"] = fmt::format("{}", r.sigma3 * 1e-6);
  t.attributes["specimen_key"] = r.specimen_key;
  write_csv(t, dir + "/curve.csv");
  write_hdf5(t, dir + "/curve.h5");
  PlotSpec p;
  p.title = fmt::format("{} sigma3 = {:g} MPa: peak {:.1f} MPa, E {:.2f} GPa", r.test,
                        r.sigma3 * 1e-6, r.peak_stress * 1e-6, r.young_modulus * 1e-9);
  p.x_label = "axial strain (-)";
  p.y_label = "stress (MPa)";
  p.series = {{"axial_strain", "axial_stress", "axial stress sigma1"},
              {"axial_strain", "deviatoric_stress", "deviatoric stress"}};
  p.y2_label = "volumetric strain (-), compression positive";
  p.series_y2 = {{"axial_strain", "volumetric_strain", "volumetric strain"}};
  nlohmann::ordered_json files;
  files["csv"] = dir + "/curve.csv";
  files["hdf5"] = dir + "/curve.h5";
  if (write_plot(t, p, dir + "/stress_strain.png")) files["plot"] = dir + "/stress_strain.png";
  return files;
}

}  // namespace rockcut
