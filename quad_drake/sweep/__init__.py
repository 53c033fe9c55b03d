"""Robustness sweeps on Dask: ``quad-drake sweep SWEEP_FILE``.

``spec`` parses a sweep file into runs, ``runner`` runs the missing ones on a
Dask cluster and writes one JSON per run, ``report`` turns the runs on disk
into ``results.csv``, ``report.md`` and maps."""
