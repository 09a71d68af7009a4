-- rockcut campaign database, schema version 10: where the pile the mud flows through
-- begins (core/cutting/cutting.h, CutJob::pile_edge), a job option of the centres rule
-- (docs/cutting-experiments.md, E30). Jobs without it keep NULL (their parameters do not
-- name it, so their identities stay as they were); the view reads NULL as 0, the surface.

ALTER TABLE jobs ADD COLUMN pile_edge_mm REAL;
