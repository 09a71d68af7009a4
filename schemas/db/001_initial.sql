-- rockcut campaign database, schema version 1.
-- A job is identified by the hash of its resolved parameters and the physics version;
-- a campaign (one study file) links the jobs it plans. Each job's results, files and
-- provenance are written in one transaction with its status, so a result is complete
-- or absent.

CREATE TABLE campaigns (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  kind TEXT NOT NULL CHECK (kind IN ('cut', 'lab', 'suite')),
  study_file TEXT,
  study_json TEXT NOT NULL,
  created_at TEXT NOT NULL,
  updated_at TEXT NOT NULL
);

CREATE TABLE jobs (
  job_id TEXT PRIMARY KEY,
  kind TEXT NOT NULL CHECK (kind IN ('cut', 'lab')),
  params_json TEXT NOT NULL,            -- canonical resolved parameters
  dim TEXT, material TEXT, material_key TEXT, fidelity TEXT, seed INTEGER,
  cutter TEXT, cutter_name TEXT, edge TEXT, diameter_mm REAL,
  chamfer_angle_deg REAL, chamfer_length_mm REAL, wearflat_mm REAL,
  back_rake_deg REAL, side_rake_deg REAL, doc_mm REAL, pass_count INTEGER,
  velocity_m_s REAL, confinement_mpa REAL, cut_length_mm REAL, block_width_mm REAL,
  test TEXT, sigma3_mpa REAL, size_mm REAL, strain_rate_per_s REAL,
  est_particle_steps REAL,
  status TEXT NOT NULL DEFAULT 'pending' CHECK (status IN ('pending', 'running', 'done', 'failed')),
  error TEXT, error_kind TEXT,
  attempts INTEGER NOT NULL DEFAULT 0,
  started_at TEXT, finished_at TEXT, host TEXT, wall_s REAL
);
CREATE INDEX jobs_status ON jobs (status);
CREATE INDEX jobs_cut ON jobs (confinement_mpa, doc_mm, back_rake_deg, side_rake_deg);
CREATE INDEX jobs_cutter ON jobs (cutter, edge, wearflat_mm, chamfer_angle_deg, chamfer_length_mm);
CREATE INDEX jobs_lab ON jobs (test, sigma3_mpa);

CREATE TABLE campaign_jobs (
  campaign_id INTEGER NOT NULL REFERENCES campaigns (id) ON DELETE CASCADE,
  job_id TEXT NOT NULL REFERENCES jobs (job_id),
  position INTEGER NOT NULL,            -- order in the expanded design
  label TEXT NOT NULL,                  -- the factor levels that made it
  levels_json TEXT NOT NULL,
  PRIMARY KEY (campaign_id, job_id)
);

CREATE TABLE cut_results (
  job_id TEXT NOT NULL REFERENCES jobs (job_id) ON DELETE CASCADE,
  pass INTEGER NOT NULL,
  pass_doc_mm REAL, offset_mm REAL,
  ac_mm2 REAL, ac_nominal_mm2 REAL, ac_bookkeeping_face_mm2 REAL, ac_bookkeeping_chamfer_mm2 REAL,
  mean_doc_mm REAL,
  e_mpa REAL, s_mpa REAL, m REAL, e_nominal_mpa REAL, s_nominal_mpa REAL,
  ft_mean_n REAL, ft_std_n REAL, ft_max_n REAL,
  fn_mean_n REAL, fn_std_n REAL, fn_max_n REAL,
  fl_mean_n REAL, fl_std_n REAL,
  cracks_tension INTEGER, cracks_shear INTEGER, cracks_penetration REAL, cracks_per_mm REAL,
  window_begin_mm REAL, window_end_mm REAL, window_found INTEGER, window_method TEXT,
  steps INTEGER, wall_s REAL,
  result_json TEXT NOT NULL,
  PRIMARY KEY (job_id, pass)
);

CREATE TABLE lab_results (
  job_id TEXT PRIMARY KEY REFERENCES jobs (job_id) ON DELETE CASCADE,
  peak_stress_mpa REAL, peak_deviatoric_mpa REAL, strain_at_peak REAL,
  young_modulus_gpa REAL, poisson_ratio REAL, behaviour TEXT, termination TEXT,
  cracks_tension INTEGER, cracks_shear INTEGER, porosity REAL,
  result_json TEXT NOT NULL
);

-- Provenance of the run that produced a job's stored result.
CREATE TABLE job_runs (
  job_id TEXT PRIMARY KEY REFERENCES jobs (job_id) ON DELETE CASCADE,
  code_version TEXT NOT NULL, git_commit TEXT NOT NULL, physics_version TEXT NOT NULL,
  build_type TEXT, host TEXT, threads INTEGER, seed INTEGER,
  particles INTEGER, bonds INTEGER, dt_s REAL, steps INTEGER, specimen_key TEXT,
  wall_s REAL, started_at TEXT, finished_at TEXT,
  run_json TEXT NOT NULL
);

CREATE TABLE job_files (
  job_id TEXT NOT NULL REFERENCES jobs (job_id) ON DELETE CASCADE,
  kind TEXT NOT NULL,
  pass INTEGER NOT NULL,
  path TEXT NOT NULL,
  checksum TEXT NOT NULL,
  PRIMARY KEY (job_id, kind, pass)
);

-- The views: schemas/views.sql.
