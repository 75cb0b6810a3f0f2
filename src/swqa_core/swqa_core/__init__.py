"""swqa_core: the SWQA take-off of Aguillon et al. (ECC 2021) as a ROS-free library.

Layout (one folder per part of the problem):

  schema.py    how every scenario key is declared (type, unit, range, default, doc)
  scenario/    loading, resolving and writing scenarios
  model/       the plant: aircraft parameters, dynamics (II.1)-(II.2), its input models
  design/      path and trim (V.1), (II.7)-(II.10), incremental models (III.13), LQ
               (IV.3)-(IV.5) with (IV.4), Beard-Jones (IV.7)
  control/     control laws as steppers with explicit state
  sim/         the tick clock, the plant simulator, the offline and the compiled closed loop
  analysis/    metrics, the no-fall criterion, summaries, the reproduction report
  jit.py       the compiler of the per-step formulas (numba, cached on disk): ``@kernel``
  batch.py     objects of many flights for vectorised analysis: ``stack``
  campaign/    swqa-campaign: many flights of a scenario with keys varied, and reports
  cli/         swqa-simulate, swqa-reproduce, swqa-scenario

Imports numpy, scipy, PyYAML and numba only (numba at the first kernel call; campaign/
also pyarrow, Dask, tqdm and matplotlib, where it uses them). Import what you use from its module
(``from swqa_core.scenario import load_scenario``); this package imports nothing eagerly.
"""
