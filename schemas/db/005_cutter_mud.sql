-- rockcut campaign database, schema version 5: what of the mud's pressure on the cutter
-- counts in its forces (core/cutting.h, CutJob::cutter_mud). Jobs on the study's
-- convention (contact forces only) keep NULL (their stored parameters do not name it, so
-- their identities stay as they were); the view reads NULL as 'none'.

ALTER TABLE jobs ADD COLUMN cutter_mud TEXT;
