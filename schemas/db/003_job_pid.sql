-- rockcut campaign database, schema version 3: the process running a job (with its host),
-- so that `rockcut status` can tell a 'running' job whose process is gone (interrupted).

ALTER TABLE jobs ADD COLUMN pid INTEGER;
