"""Campaigns: thousands of offline flights of one scenario with some keys varied
(docs/campaigns.md).

  spec.py      the campaign file (config/campaigns/*.yaml) and its checks
  sampling.py  each flight's values and seed, from the campaign seed
  engine.py    the flights of a chunk, stacked (swqa_core.batch) through the one plant,
               controller and metrics of swqa_core; designs cached by their keys
  results.py   the result directory: campaign.yaml, chunks, flights.parquet/.csv
  worker.py    what a worker runs: a chunk of flights from the text of campaign.yaml
  parallel.py  running the chunks: in-process, on worker processes (pool.py) or on a
               Dask scheduler (on_dask.py), resumable; faults.py their one-line errors
  report.py    the report (markdown and figures) of a result directory
  examples.py  the example campaigns and the generated blocks of docs/campaigns.md
  cli.py       swqa-campaign

Imports numpy, scipy and PyYAML; pyarrow (results), Dask (on_dask), tqdm and
matplotlib (report) only where they are used.
"""
