"""``evaluate_batch`` of two aerobat builds in one process (docs/performance.md, "Python"):

    python crates/aerobat-py/benches/batch_ab.py BASE [NEW]

BASE and NEW are importable names of two builds of the package (NEW defaults to ``aerobat``);
make BASE by copying an installed build's package directory under another name, e.g.
``cp -r $SITE/aerobat $SITE/aerobat_base`` before installing the new build. Each round measures
both, one after the other (the best of three repeats each), so load on a shared machine hits
them alike; it prints the median of the rounds and the ratio of the medians.
"""

import importlib
import statistics
import sys

from bench import batch_inputs, batch_rate


def main():
    base_name = sys.argv[1]
    new_name = sys.argv[2] if len(sys.argv) > 2 else "aerobat"
    n, rounds = 100_000, 9
    base = batch_inputs(importlib.import_module(base_name), n)
    new = batch_inputs(importlib.import_module(new_name), n)
    rates = {base_name: [], new_name: []}
    for _ in range(rounds):
        rates[base_name] += batch_rate(base, n, rounds=1)
        rates[new_name] += batch_rate(new, n, rounds=1)
    for name, values in rates.items():
        print(f"{name}: median {statistics.median(values) / 1e6:.2f} M evaluations/s "
              f"(rounds {min(values) / 1e6:.2f} .. {max(values) / 1e6:.2f})")
    ratio = statistics.median(rates[new_name]) / statistics.median(rates[base_name])
    print(f"{new_name} / {base_name}: {ratio:.3f}")


if __name__ == "__main__":
    main()
