"""Timing and report helpers of the benchmarks."""

import collections
import contextlib
import json
import statistics
import time
from pathlib import Path

from quad_drake.files import write_atomically


def save_report(report, out_dir, name):
    """``report`` as ``out_dir/<name>.json`` (atomically); returns it."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    write_atomically(out_dir / f"{name}.json", json.dumps(report, indent=2) + "\n")
    return report


def median_time(function, repeats, number):
    """Median over ``repeats`` of the mean time of ``number`` calls (s)."""
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(number):
            function()
        samples.append((time.perf_counter() - start) / number)
    return statistics.median(samples)


@contextlib.contextmanager
def timed_callbacks(classes):
    """Wraps every ``_calc*`` and ``_update*`` method, ``DoCalcTimeDerivatives``
    and ``__call__`` (a monitor) of
    ``classes`` (before the systems are built, as Drake keeps the bound
    methods it is given) and yields {name: [calls, exclusive seconds]}:
    time spent in a callback minus that of the wrapped callbacks it
    triggers."""
    totals = collections.defaultdict(lambda: [0, 0.0])
    children = []
    originals = []

    def wrap(cls, name, method):
        label = f"{cls.__name__}.{name}"

        def timed(*args, **kwargs):
            start = time.perf_counter()
            children.append(0.0)
            try:
                return method(*args, **kwargs)
            finally:
                elapsed = time.perf_counter() - start
                entry = totals[label]
                entry[0] += 1
                entry[1] += elapsed - children.pop()
                if children:
                    children[-1] += elapsed
        return timed

    for cls in classes:
        for name, method in list(vars(cls).items()):
            if callable(method) and (name.startswith(("_calc", "_update"))
                                     or name in ("DoCalcTimeDerivatives", "__call__")):
                originals.append((cls, name, method))
                setattr(cls, name, wrap(cls, name, method))
    try:
        yield totals
    finally:
        for cls, name, method in originals:
            setattr(cls, name, method)
