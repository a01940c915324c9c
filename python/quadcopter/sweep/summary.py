"""A sweep's summary: the failure rate with its Wilson interval, percentiles of each metric
(``summary.json``, ``summary.txt``) and the figure (``summary.png``)."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Dict, Mapping, Tuple

import numpy as np

from .spec import METRICS


_UNITS = {"final_error": "m", "max_error": "m", "max_attitude": "rad", "saturation_time": "s", "settle_time": "s",
          "min_z": "m"}
_Z95 = 1.959963984540054  # the standard normal's 97.5 % quantile


def wilson_interval(failures: int, n: int, z: float = _Z95) -> Tuple[float, float]:
    """Wilson score interval of a binomial proportion (default 95 %): (low, high); (0, 1) for n = 0."""
    if n == 0:
        return 0.0, 1.0
    p = failures / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z / denom * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


PERCENTILES = (0, 5, 25, 50, 75, 95, 100)


def summarize(table) -> Dict[str, Any]:
    """Failure rate (with its Wilson 95 % interval), counts and percentiles (PERCENTILES) of each
    numeric metric of a sweep table, over the flights where it is defined (not NaN)."""
    n = int(len(table))
    failures = int(table["failed"].sum())
    low, high = wilson_interval(failures, n)
    out: Dict[str, Any] = {"flights": n, "failures": failures, "failure_rate": failures / n if n else float("nan"),
                           "failure_rate_95ci": [low, high],
                           "diverged": int(table["diverged"].sum())}
    if "crashed" in table:
        out["crashed"] = int(table["crashed"].sum())
    pct: Dict[str, Any] = {}
    for m in METRICS:
        if m in table and table[m].dtype.kind == "f":
            v = table[m].to_numpy()
            v = v[np.isfinite(v)]
            pct[m] = {"defined": int(v.size),
                      **({f"p{q}": float(x) for q, x in zip(PERCENTILES, np.percentile(v, PERCENTILES))} if v.size else {})}
    out["percentiles"] = pct
    return out


def summary_text(spec_name: str, s: Mapping[str, Any]) -> str:
    lo, hi = s["failure_rate_95ci"]
    lines = [f"sweep {spec_name}: {s['flights']} flights, {s['failures']} failed "
             f"(rate {s['failure_rate']:.4f}, 95% CI [{lo:.4f}, {hi:.4f}]), {s['diverged']} diverged"]
    rows = [("metric", "defined") + tuple(f"p{q}" for q in PERCENTILES)]
    for m, p in s["percentiles"].items():
        rows.append((m, str(p["defined"])) + tuple(f"{p[f'p{q}']:.4g}" if f"p{q}" in p else "-" for q in PERCENTILES))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for j, r in enumerate(rows):
        lines.append("  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip())
        if j == 0:
            lines.append("  ".join("-" * w for w in widths))
    return "\n".join(lines)


def plot_summary(table, summary: Mapping[str, Any], title: str, path: Path) -> None:
    """Histograms of each numeric metric, failed flights stacked in red: one PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = [m for m in summary["percentiles"] if summary["percentiles"][m]["defined"]]
    ncol = min(3, max(1, len(cols)))
    nrow = max(1, math.ceil(len(cols) / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.2 * nrow), squeeze=False)
    failed = table["failed"].to_numpy()
    for ax, m in zip(axes.flat, cols):
        v = table[m].to_numpy()
        ok = np.isfinite(v)
        bins = np.histogram_bin_edges(v[ok], bins=30)
        ax.hist([v[ok & ~failed], v[ok & failed]], bins=bins, stacked=True, color=["tab:blue", "tab:red"],
                label=["ok", "failed"])
        ax.set_xlabel(f"{m} [{_UNITS[m]}]")
        ax.set_ylabel("flights")
    for ax in list(axes.flat)[len(cols):]:
        ax.axis("off")
    if cols:
        axes.flat[0].legend()
    lo, hi = summary["failure_rate_95ci"]
    fig.suptitle(f"{title}: {summary['flights']} flights, failure rate {summary['failure_rate']:.3f} "
                 f"(95% CI {lo:.3f}-{hi:.3f})")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
