"""The controller design: path and trim, incremental models, LQ, Beard-Jones."""
