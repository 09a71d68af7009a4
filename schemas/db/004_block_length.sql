-- rockcut campaign database, schema version 4: the block's length when a job sets it
-- (a longer block for a longer cut). Jobs on the profile's block keep NULL (their stored
-- parameters do not name it, so their identities stay as they were); NULL reads as the
-- profile's length (docs/cutting.md). The view also shows how well each steady window
-- pins its means down and whether it was steady (core/cut_signal.h, WindowPrecision),
-- from the stored pass record (NULL for records written before they carried them).

ALTER TABLE jobs ADD COLUMN block_length_mm REAL;
