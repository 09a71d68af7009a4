-- rockcut campaign database, schema version 6: the early stop on precision (issue 22,
-- core/cutting/cut_signal.h, precision_stop). A job's target and minimum steady travel
-- are stored with its parameters (NULL: the job cut its whole block); the view shows
-- where each pass stopped and why.

ALTER TABLE jobs ADD COLUMN precision_pct REAL;
ALTER TABLE jobs ADD COLUMN min_steady_mm REAL;
