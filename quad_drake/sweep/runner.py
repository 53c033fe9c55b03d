"""Running a sweep on Dask: one run per worker process, resumable.

Without a scheduler address an embedded ``distributed.LocalCluster`` starts
with processes and one thread each: pydrake's Python systems must not run in
several threads of one process (Drake's own ``MonteCarloSimulation`` binding
is serial for that reason). With an address, the runs go to that cluster's
workers. Each task builds its diagram inside the worker from the run's
scenario YAML (Drake systems do not pickle) and returns only metrics.

Every finished run is ``DIR/runs/<id>.json`` (scenario YAML, status,
metrics, wall time), written to a temporary file and renamed into place, so
that an interrupted sweep loses at most the runs in flight and a rerun skips
the ids already on disk.
"""

import json
import os
import signal
import time
import traceback
from pathlib import Path

from distributed import Client, LocalCluster, as_completed
from tqdm import tqdm

from quad_drake.analysis.metrics import contact_lost, run_metrics
from quad_drake.files import write_atomically
from quad_drake.scenario import ScenarioError, scenario_from_yaml
from quad_drake.simulation import simulate
from quad_drake.sweep.spec import SweepSpec


def run_one(run_id, scenario_yaml, point, controller, seed, runs_dir):
    """Simulates one run (in a worker process) and writes its JSON; a run
    that raises is recorded as failed, not raised."""
    start = time.perf_counter()
    record = {"id": run_id, "point": point, "controller": controller, "seed": seed,
              "scenario": scenario_yaml}
    try:
        scenario = scenario_from_yaml(scenario_yaml, f"run {run_id}")
        result = simulate(scenario)
        logs = result.logs
        metrics = run_metrics(logs, result.simulated_time / max(result.wall_time, 1e-9),
                              scenario.description().effort_limits, scenario.true_mass())
        metrics["contact_lost"] = contact_lost(logs)
        metrics["simulated_time"] = result.simulated_time
        record.update(status=result.status, metrics={
            k: (v if not isinstance(v, float) or v == v else None) for k, v in metrics.items()})
    except ScenarioError as e:
        # Its plan cannot hold (a crawl's path or reach): refused before
        # anything was simulated, as `quad-drake simulate` refuses it.
        record.update(status=f"refused: {e}", metrics={})
    except Exception as e:  # noqa: BLE001 -- a failed run is a row, not a crash
        record.update(status=f"failed: {type(e).__name__}: {e}", metrics={},
                      traceback=traceback.format_exc(limit=5))
    record["wall_time"] = time.perf_counter() - start
    write_atomically(Path(runs_dir) / f"{run_id}.json", json.dumps(record, indent=1) + "\n")
    return record


def done_ids(runs_dir) -> set:
    """The ids of the runs on disk."""
    return {p.stem for p in Path(runs_dir).glob("*.json")}


class SchedulerError(ValueError):
    """The Dask scheduler given cannot be reached."""


class _Terminated(Exception):
    """SIGTERM, turned into an exception in the main thread."""


def run_sweep(spec: SweepSpec, out_dir, scheduler=None, workers=None, resume=True,
              dashboard=False, progress=True):
    """Runs the sweep's missing runs on Dask; returns (ran, skipped, status):
    status "completed" or "interrupted"."""
    runs_dir = Path(out_dir) / "runs"
    runs_dir.mkdir(parents=True, exist_ok=True)
    finished = done_ids(runs_dir) if resume else set()
    todo = [run for run in spec.runs if run.id not in finished]
    skipped = len(spec.runs) - len(todo)
    if not todo:
        return 0, skipped, "completed"
    # SIGINT (Ctrl-C, or `kill -INT` of a sweep started in the background,
    # where the shell ignores it) and SIGTERM (a cluster's or kill's) stop
    # the sweep, keeping every finished run.
    previous = (signal.signal(signal.SIGINT, signal.default_int_handler),
                signal.signal(signal.SIGTERM, _raise_terminated))
    cluster = None
    ran, status = 0, "completed"
    try:
        if scheduler:
            try:
                client = Client(scheduler, timeout="5s")
            except (OSError, TimeoutError) as e:
                raise SchedulerError(f"--scheduler: cannot reach {scheduler}: {e}") from e
        else:
            cluster = LocalCluster(
                n_workers=workers or os.cpu_count(), threads_per_worker=1, processes=True,
                dashboard_address="127.0.0.1:8787" if dashboard else None,
                host="127.0.0.1", silence_logs=40)
            client = Client(cluster)
        futures = [client.submit(run_one, run.id, run.scenario_yaml, run.point,
                                 run.controller, run.seed, str(runs_dir), key=f"run-{run.id}",
                                 pure=False)
                   for run in todo]
        failures = 0
        bar = tqdm(total=len(spec.runs), initial=skipped, disable=not progress,
                   desc=f"sweep {spec.name}", unit="run")
        try:
            for future in as_completed(futures):
                record = future.result()
                ran += 1
                failures += record["status"] != "completed"
                bar.set_postfix(failed=failures, refresh=False)
                bar.update(1)
        finally:
            bar.close()
    except (KeyboardInterrupt, _Terminated):
        status = "interrupted"
    finally:
        signal.signal(signal.SIGINT, previous[0])
        signal.signal(signal.SIGTERM, previous[1])
        if "client" in locals():
            client.close()
        if cluster is not None:
            cluster.close()
    return ran, skipped, status


def _raise_terminated(signum, frame):
    raise _Terminated()
