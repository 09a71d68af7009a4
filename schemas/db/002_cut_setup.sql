-- rockcut campaign database, schema version 2: the cutting test's setup (block or slab).
-- Block jobs keep NULL (their stored parameters do not name it, so their identities
-- stay as they were); the view reads NULL as 'block'.

ALTER TABLE jobs ADD COLUMN setup TEXT;
