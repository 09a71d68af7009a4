-- rockcut campaign database, schema version 3: the process running a job (with its host),
-- so that `rockcut status` can tell a 'running' job whose process is gone (interrupted).

ALTER TABLE jobs ADD COLUMN pid INTEGER;

DROP VIEW v_jobs;
CREATE VIEW v_jobs AS
SELECT c.name AS study, cj.position, cj.label, j.job_id, j.kind, j.status, j.error_kind, j.error,
       j.attempts, j.started_at, j.finished_at, j.host, j.pid, j.wall_s
FROM campaign_jobs cj JOIN campaigns c ON c.id = cj.campaign_id JOIN jobs j ON j.job_id = cj.job_id;
