"""Robust design: the paper's design parameters chosen for P(success) over a campaign of
uncertain flights, and proved on flights the search never saw (docs/tuning.md).

  spec.py       the tuning file (config/tuning/*.yaml) and its checks
  evaluate.py   a candidate's training flights (the campaign engine), its score J, where
                the flights fly (in-process, worker processes, Dask scheduler)
  optimiser.py  CMA-ES (pycma) in the unit cube, seeded and replayable
  search.py     the run: generations, budget, resume, sensitivity profile, validation,
                the record and the tuned scenario file
  store.py      the tuning directory and the record's files
  paired.py     two designs on the same flights: rates, McNemar's exact test, metrics
  report.py     the report of a record: tables and figures
  examples.py   the shipped example and the generated blocks of docs/tuning.md
  cli.py        swqa-tune

Imports numpy, scipy and PyYAML; pycma (the search), pyarrow, Dask and matplotlib only
where they are used.
"""
