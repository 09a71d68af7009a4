-- rockcut campaign database: the views, as this rockcut defines them. They hold no data,
-- so they are not migrated step by step: whenever a migration runs (schemas/db/), in its
-- transaction, the views are dropped and created anew from this file. A change here comes
-- with a migration (a comment-only one will do) so that older databases take it.
-- Friendly views for sqlite3 and pandas: parameters and results side by side.

DROP VIEW IF EXISTS v_cut_results;
DROP VIEW IF EXISTS v_lab_results;
DROP VIEW IF EXISTS v_jobs;

-- One row per pass of every finished cut. Columns added since version 1 read their
-- defaults for older jobs: NULL setup is 'block', confinement_loads 'touching', pile_edge_mm
-- the card's edge the cut recorded (job_runs.run_json) or the job's or 0, cutter_mud
-- 'none', precision_pct 0, stopped_by 'end of block'.
CREATE VIEW v_cut_results AS
SELECT j.job_id, j.dim, j.material, j.fidelity, j.seed, j.cutter, j.cutter_name, j.edge,
       j.diameter_mm, j.chamfer_angle_deg, j.chamfer_length_mm, j.wearflat_mm,
       j.back_rake_deg, j.side_rake_deg, j.doc_mm, j.pass_count, j.velocity_m_s,
       j.confinement_mpa, j.cut_length_mm, j.block_width_mm, COALESCE(j.setup, 'block') AS setup,
       j.block_length_mm, COALESCE(j.confinement_loads, 'touching') AS confinement_loads,
       COALESCE(json_extract(p.run_json, '$.pile_edge_mm'), j.pile_edge_mm, 0) AS pile_edge_mm,
       COALESCE(j.cutter_mud, 'none') AS cutter_mud,
       COALESCE(j.precision_pct, 0) AS precision_pct, j.min_steady_mm,
       r.pass, r.pass_doc_mm, r.offset_mm, r.ac_mm2, r.ac_nominal_mm2,
       r.ac_bookkeeping_face_mm2, r.ac_bookkeeping_chamfer_mm2, r.mean_doc_mm,
       r.e_mpa, r.s_mpa, r.m, r.e_nominal_mpa, r.s_nominal_mpa,
       r.ft_mean_n, r.ft_std_n, r.ft_max_n, r.fn_mean_n, r.fn_std_n, r.fn_max_n,
       r.fl_mean_n, r.fl_std_n, r.cracks_tension, r.cracks_shear, r.cracks_penetration,
       r.cracks_per_mm, r.window_begin_mm, r.window_end_mm, r.window_found,
       json_extract(r.result_json, '$.e_ci95_pct') AS e_ci95_pct,
       json_extract(r.result_json, '$.m_ci95_pct') AS m_ci95_pct,
       json_extract(r.result_json, '$.ft_drift_pct') AS ft_drift_pct,
       json_extract(r.result_json, '$.steady_state') AS steady_state,
       COALESCE(json_extract(r.result_json, '$.stopped_by'), 'end of block') AS stopped_by,
       json_extract(r.result_json, '$.cut_to_mm') AS cut_to_mm,
       p.particles, p.dt_s, p.steps AS total_steps, r.wall_s AS pass_wall_s, j.wall_s,
       p.threads, p.physics_version
FROM jobs j JOIN cut_results r ON r.job_id = j.job_id LEFT JOIN job_runs p ON p.job_id = j.job_id
WHERE j.status = 'done';

CREATE VIEW v_lab_results AS
SELECT j.job_id, j.dim, j.material, j.seed, j.test, j.sigma3_mpa, j.size_mm, j.strain_rate_per_s,
       l.peak_stress_mpa, l.peak_deviatoric_mpa, l.strain_at_peak, l.young_modulus_gpa,
       l.poisson_ratio, l.behaviour, l.termination, l.cracks_tension, l.cracks_shear, l.porosity,
       p.particles, p.dt_s, p.steps, j.wall_s
FROM jobs j JOIN lab_results l ON l.job_id = j.job_id LEFT JOIN job_runs p ON p.job_id = j.job_id
WHERE j.status = 'done';

CREATE VIEW v_jobs AS
SELECT c.name AS study, cj.position, cj.label, j.job_id, j.kind, j.status, j.error_kind, j.error,
       j.attempts, j.started_at, j.finished_at, j.host, j.pid, j.wall_s
FROM campaign_jobs cj JOIN campaigns c ON c.id = cj.campaign_id JOIN jobs j ON j.job_id = cj.job_id;
