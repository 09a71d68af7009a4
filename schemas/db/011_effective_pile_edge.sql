-- rockcut campaign database, schema version 11: the pile's edge the cut used. A card may
-- carry one (cutter_contact.pile_edge_mm, rockcut calibrate's `fit: pile_edge`) that the
-- centres rule takes when the job sets none, so the job's column alone showed 0 for it.
-- Cuts since this version record the effective edge in their run (job_runs.run_json);
-- older rows keep the job's option, as before.

DROP VIEW v_cut_results;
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
