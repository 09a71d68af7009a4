-- rockcut campaign database, schema version 8: what the mud pressure loads
-- (core/cutting.h, CutJob::confinement_loads), a job option since the pile's load became a
-- suspect (docs/cutting-experiments.md, E19). Jobs on the study's lamp (the body and the
-- debris touching it) keep NULL (their stored parameters do not name it, so their
-- identities stay as they were); the view reads NULL as 'touching'.

ALTER TABLE jobs ADD COLUMN confinement_loads TEXT;
