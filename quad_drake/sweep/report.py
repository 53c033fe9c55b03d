"""A sweep's results: ``results.csv``, ``report.md`` and the maps.

Rebuilt from ``DIR/runs/*.json`` (only the runs of the sweep file), so that
it reflects whatever has finished, also after an interrupted sweep.

A run *survives* when it completed (no fall, no error), kept every foot in
contact, and stayed within the sweep's ``success`` limits (largest foot slip
and trunk tilt). Success rates carry 95 % Wilson score intervals.
"""

import csv
import io
import json
import math
from pathlib import Path

import numpy as np

from quad_drake.analysis.metrics import METRIC_NAMES
from quad_drake.analysis.plotting import plt, save_figure
from quad_drake.files import write_atomically

Z_95 = 1.959963984540054


def wilson_interval(successes, n, z=Z_95):
    """The Wilson score interval of a binomial proportion: (lo, hi)."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def survived(record, success, require_contact=True) -> bool:
    metrics = record.get("metrics") or {}
    return (record["status"] == "completed"
            and not (require_contact and metrics.get("contact_lost", True))
            and all((metrics.get(key) is not None and metrics[key] <= limit)
                    for key, limit in success.items()))


def _label(value):
    return json.dumps(value) if isinstance(value, list) else f"{value:g}" \
        if isinstance(value, float) else str(value)


def load_records(spec, out_dir) -> list:
    runs_dir = Path(out_dir) / "runs"
    records = []
    for run in spec.runs:
        path = runs_dir / f"{run.id}.json"
        if path.exists():
            record = json.loads(path.read_text())
            # The run's id is its scenario's; its name is the one the sweep
            # file gives its controller now (a run done under another name,
            # or in another sweep, counts under this one).
            record["controller"] = run.controller
            record["survived"] = survived(record, spec.success, spec.require_contact)
            records.append(record)
    return records


def write_results(spec, records, out_dir) -> Path:
    """``results.csv``: a row per run: id, the swept paths, controller,
    seed, status, survived, every metric, wall time."""
    metric_keys = list(METRIC_NAMES) + ["contact_lost", "simulated_time"]
    stream = io.StringIO()
    writer = csv.writer(stream)
    writer.writerow(["id", *spec.paths, "controller", "seed", "status", "survived",
                     *metric_keys, "wall_time"])
    for r in records:
        metrics = r.get("metrics") or {}
        writer.writerow([r["id"], *(_label(r["point"][p]) for p in spec.paths),
                         r["controller"], r["seed"], r["status"], int(r["survived"]),
                         *(metrics.get(k, "") for k in metric_keys), f"{r['wall_time']:.3f}"])
    path = Path(out_dir) / "results.csv"
    write_atomically(path, stream.getvalue())
    return path


def _rate(records):
    n = len(records)
    k = sum(r["survived"] for r in records)
    lo, hi = wilson_interval(k, n)
    return f"{k}/{n} ({100 * k / n:.0f} %, 95 % CI {100 * lo:.0f}–{100 * hi:.0f} %)" if n else "–"


def _worst(records, key, sense) -> str:
    """The smallest (``sense`` "min") or largest value of metric ``key``
    over the records that have it, "–" for none."""
    values = [r["metrics"][key] for r in records if (r.get("metrics") or {}).get(key) is not None]
    return f"{(min if sense == 'min' else max)(values):.4g}" if values else "–"


def _median(records, key):
    values = [r["metrics"][key] for r in records
              if (r.get("metrics") or {}).get(key) is not None]
    return float(np.median(values)) if values else float("nan")


# A random numeric path's values are binned into this many equal bins.
RANDOM_BINS = 4
# The success rate a "largest value" of the report must reach.
RATE_TARGET = 0.9


def _bins(spec, path):
    """Edges of a random numeric path's bins, or None (a grid path, or
    values that are not numbers)."""
    values = [run.point[path] for run in spec.runs]
    if path in spec.grid_paths or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return None
    return np.linspace(min(values), max(values), RANDOM_BINS + 1)


def _cell(edges, value):
    """The label of a value in the report: itself, or its bin among ``edges``
    (``_bins``)."""
    if edges is None:
        return _label(value)
    i = min(int(np.searchsorted(edges, value, side="right")) - 1, RANDOM_BINS - 1)
    return f"[{edges[i]:.3g}, {edges[i + 1]:.3g}{']' if i == RANDOM_BINS - 1 else ')'}"


def _values(spec, path):
    """The labels of ``path``'s values or bins: sorted if numbers, else in
    the sweep file's order."""
    edges = _bins(spec, path)
    if edges is not None:
        return list(dict.fromkeys(_cell(edges, v) for v in edges[:-1]))
    values = [run.point[path] for run in spec.runs]
    if all(isinstance(v, (int, float)) for v in values):
        values = sorted(set(values))
    return list(dict.fromkeys(_label(v) for v in values))


def _split(spec, records):
    """(heading, records) per value of ``spec.split_by``, or one group."""
    if spec.split_by is None:
        return [("", records)]
    groups = {}
    for r in records:
        value = (r.get("metrics") or {}).get(spec.split_by)
        groups.setdefault(_label(value) if value is not None else "–", []).append(r)
    return [(f" with `{spec.split_by}` = {key}", rows) for key, rows in sorted(groups.items())]


def largest_value_at_rate(records, path, target=RATE_TARGET):
    """(value, successes, runs) of the largest numeric value of ``path``
    whose runs survived at an observed rate ≥ ``target``, or None."""
    values = sorted({r["point"][path] for r in records})
    best = None
    for value in values:
        rows = [r for r in records if r["point"][path] == value]
        k = sum(r["survived"] for r in rows)
        if rows and k / len(rows) >= target:
            best = (value, k, len(rows))
    return best


def write_report(spec, records, out_dir) -> Path:
    """``report.md`` and the plots: success per controller and per swept
    value, the largest value of each swept path every run survived, and
    maps (2-D grids) or curves (one path)."""
    out_dir = Path(out_dir)
    controllers = list(dict.fromkeys(run.controller for run in spec.runs))
    contact = ("with every foot in contact (a walk: with the CoM inside the measured "
               "support polygon) and " if spec.require_contact else "")
    on_disk = len(records)
    refused = [r for r in records if r["status"].startswith("refused")]
    records = [r for r in records if not r["status"].startswith("refused")]
    lines = [f"# Sweep `{spec.name}`", "",
             f"{on_disk} of {len(spec.runs)} runs on disk. A run survives if it "
             f"completed {contact}"
             + ", ".join(f"{k} ≤ {v:g}" for k, v in spec.success.items()) + "."]
    if spec.refused or refused:
        lines += ["", f"Refused before simulating, and counted in no rate below: "
                  f"{len(spec.refused)} points whose scenario does not validate (left out "
                  f"of the runs) and {len(refused)} runs whose plan cannot hold (a scenario "
                  f"error at build)."
                  + "".join(f" The first {kind}: {message}" for kind, message in (
                      ("point", spec.refused[0][1] if spec.refused else None),
                      ("run", refused[0]["status"] if refused else None)) if message)]
    lines += ["", "| controller | survived | median foot RMS (mm) | median force RMS (N) |",
              "|---|---|---|---|"]
    for c in controllers:
        rows = [r for r in records if r["controller"] == c]
        lines.append(f"| {c} | {_rate(rows)} | {1e3 * _median(rows, 'foot_rms_m'):.3f} "
                     f"| {_median(rows, 'force_rms_N'):.2f} |")
    for heading, group in _split(spec, records):
        for path in spec.grid_paths:
            numeric = all(isinstance(r["point"][path], (int, float)) for r in group)
            if not numeric or not group:
                continue
            lines += ["", f"## Largest `{path}` survived at ≥ {100 * RATE_TARGET:.0f} %"
                      f"{heading}", "", "| controller | value | survived (95 % CI) |",
                      "|---|---|---|"]
            for c in controllers:
                best = largest_value_at_rate([r for r in group if r["controller"] == c], path)
                if best is None:
                    lines.append(f"| {c} | none | |")
                    continue
                value, k, n = best
                lo, hi = wilson_interval(k, n)
                lines.append(f"| {c} | {_label(value)} | {k}/{n} "
                             f"({100 * lo:.0f}–{100 * hi:.0f} %) |")
    for path in spec.paths:
        values, edges = _values(spec, path), _bins(spec, path)
        for heading, group in _split(spec, records):
            lines += ["", f"## Survival per `{path}`"
                      + (" (binned)" if edges is not None else "") + heading, "",
                      "| controller | " + " | ".join(values) + " |",
                      "|---|" + "---|" * len(values)]
            for c in controllers:
                cells = [_rate([r for r in group if r["controller"] == c
                                and _cell(edges, r["point"][path]) == v])
                         for v in values]
                lines.append(f"| {c} | " + " | ".join(cells) + " |")
            for metric, sense in spec.worst.items():
                lines += ["", f"### The {'least' if sense == 'min' else 'largest'} `{metric}` "
                          f"per `{path}`" + heading, "",
                          "| controller | " + " | ".join(values) + " |",
                          "|---|" + "---|" * len(values)]
                for c in controllers:
                    cells = [_worst([r for r in group if r["controller"] == c
                                     and _cell(edges, r["point"][path]) == v], metric, sense)
                             for v in values]
                    lines.append(f"| {c} | " + " | ".join(cells) + " |")
        if edges is not None:
            continue
        lines += ["", f"Values of `{path}` at which every run survived, per controller"
                  + (" and other swept values" if len(spec.grid_paths) > 1 else "") + ":", ""]
        for c in controllers:
            lines.append(f"- {c}: " + "; ".join(
                f"{other}: {values}" if other else values
                for other, values in _limits(records, spec, path, c)))
    figures = _plots(spec, records, controllers, out_dir)
    if figures:
        lines += ["", "## Plots", ""] + [f"![{f.stem}]({f.name})" for f in figures]
    path = out_dir / "report.md"
    write_atomically(path, "\n".join(lines) + "\n")
    return path


def _limits(records, spec, path, controller):
    """(other swept values, the values of ``path`` at which every run
    survived)."""
    others = [p for p in spec.grid_paths if p != path]
    groups = {}
    for r in records:
        if r["controller"] == controller:
            key = ", ".join(f"{p} = {_label(r['point'][p])}" for p in others)
            groups.setdefault(key, []).append(r)
    result = []
    for key, rows in groups.items():
        present = {_label(r["point"][path]) for r in rows}
        survived_at = [v for v in _values(spec, path) if v in present and all(
            r["survived"] for r in rows if _label(r["point"][path]) == v)]
        result.append((key, ", ".join(survived_at) or "none"))
    return result


def _plots(spec, records, controllers, out_dir):
    if not records:
        return []
    figures = []
    numeric = [p for p in spec.grid_paths if all(
        isinstance(r["point"][p], (int, float)) for r in records)]
    if len(spec.grid_paths) == 1 and numeric:
        (path,) = spec.grid_paths
        fig, axes = plt.subplots(1, 2, figsize=(11, 4))
        for c in controllers:
            rows = [r for r in records if r["controller"] == c]
            values = sorted({r["point"][path] for r in rows})
            rate = [np.mean([r["survived"] for r in rows if r["point"][path] == v]) for v in values]
            foot = [_median([r for r in rows if r["point"][path] == v], "foot_rms_m")
                    for v in values]
            axes[0].plot(values, rate, "o-", label=c)
            axes[1].semilogy(values, np.asarray(foot) * 1e3, "o-", label=c)
        axes[0].set_ylabel("survived (fraction)")
        axes[1].set_ylabel("median foot RMS (mm)")
        for ax in axes:
            ax.set_xlabel(path)
            ax.legend(fontsize="small")
        figures.append(save_figure(fig, out_dir / "curves.png", dpi=100))
    elif len(spec.grid_paths) == 2:
        x_path, y_path = spec.grid_paths
        xs, ys = _values(spec, x_path), _values(spec, y_path)
        for metric, title in (("survived", "survived (fraction)"),
                              ("foot_rms_m", "median foot RMS (mm)")):
            columns = min(3, len(controllers))
            rows_ = math.ceil(len(controllers) / columns)
            fig, axes = plt.subplots(rows_, columns, figsize=(4.5 * columns, 3.6 * rows_),
                                     squeeze=False)
            for ax in axes.ravel()[len(controllers):]:
                ax.axis("off")
            for ax, c in zip(axes.ravel(), controllers):
                grid = np.full((len(ys), len(xs)), np.nan)
                for i, y in enumerate(ys):
                    for j, x in enumerate(xs):
                        rows = [r for r in records if r["controller"] == c
                                and _label(r["point"][x_path]) == x
                                and _label(r["point"][y_path]) == y]
                        if rows:
                            grid[i, j] = (np.mean([r["survived"] for r in rows])
                                          if metric == "survived"
                                          else 1e3 * _median(rows, metric))
                image = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
                ax.set_xticks(range(len(xs)), xs, rotation=45, fontsize="small")
                ax.set_yticks(range(len(ys)), ys, fontsize="small")
                ax.set_xlabel(x_path)
                ax.set_ylabel(y_path)
                ax.set_title(c, fontsize="small")
                fig.colorbar(image, ax=ax)
            fig.suptitle(title)
            figures.append(save_figure(fig, out_dir / f"map_{metric}.png", dpi=100))
    return figures

