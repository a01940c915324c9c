"""A sweep's output folder: the chunk files (written atomically), resuming from the chunks on disk,
and the joined table (Parquet or CSV)."""
from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import List, Optional, Sequence, Tuple, Union

from .spec import SweepSpec


FORMATS = ("parquet", "csv")
_CHUNK_RE = re.compile(r"^flights-(\d{12})-(\d{12})\.(parquet|csv)$")


def _default_format() -> str:
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        return "csv"
    return "parquet"


def _write_table(df, path: Path, fmt: str) -> None:
    """Write atomically (a temporary file renamed), so that a chunk on disk is always whole."""
    tmp = path.with_name(path.name + ".tmp")
    if fmt == "parquet":
        df.to_parquet(tmp, index=False)
    else:
        df.to_csv(tmp, index=False, float_format="%.17g")
    os.replace(tmp, path)


_INT_COLUMNS = ("flight", "grid", "wind_seed")
_BOOL_COLUMNS = ("crashed", "diverged", "failed")


def read_table(path: Union[str, os.PathLike], columns: Optional[Sequence[str]] = None):
    """A sweep's table file (``flights.parquet`` / ``.csv``, or a chunk) as a pandas DataFrame with the
    dtypes it was written with (for CSV: integers for the flight, grid and wind seed, booleans for the
    flags, float64 for the rest, so that a column of whole numbers stays float)."""
    return _read_table(Path(path), Path(path).suffix[1:], columns)


def _read_table(path: Path, fmt: str, columns: Optional[Sequence[str]] = None):
    import pandas as pd

    if fmt not in FORMATS:
        raise ValueError(f"{path}: not a sweep table (.parquet or .csv)")

    if fmt == "parquet":
        return pd.read_parquet(path, columns=None if columns is None else list(columns))
    header = pd.read_csv(path, nrows=0).columns
    dtypes = {c: ("int64" if c in _INT_COLUMNS else "bool" if c in _BOOL_COLUMNS else "float64") for c in header}
    return pd.read_csv(path, usecols=None if columns is None else list(columns), dtype=dtypes)


def _prepare(out: Path, spec: SweepSpec, fmt: str) -> List[Tuple[int, int]]:
    """Create the folder (or check it holds this sweep) and return the chunks already on disk."""
    try:
        (out / "chunks").mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ValueError(f"output folder {out}: cannot create it ({e.strerror})") from None
    manifest = {"spec": spec.to_dict(), "format": fmt}
    mpath = out / "spec.json"
    if mpath.exists():
        try:
            old = json.loads(mpath.read_text())
        except (OSError, ValueError) as e:
            raise ValueError(f"{mpath}: unreadable ({e}); remove the folder or choose another") from None
        if old.get("spec") != manifest["spec"]:
            raise ValueError(f"output folder {out} holds another sweep (its spec.json differs); choose another "
                             f"folder or remove it")
        if old.get("format") != fmt:
            raise ValueError(f"output folder {out} holds {old.get('format')} chunks; resume with that format")
    else:
        tmp = mpath.with_name("spec.json.tmp")
        tmp.write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n")
        os.replace(tmp, mpath)
    done = []
    for p in (out / "chunks").iterdir():
        m = _CHUNK_RE.match(p.name)
        if m and m.group(3) == fmt:
            a, b = int(m.group(1)), int(m.group(2))
            if a < b <= spec.n_flights:
                done.append((a, b))
    done.sort()
    for (a0, b0), (a1, b1) in zip(done, done[1:]):
        if a1 < b0:
            raise ValueError(f"{out / 'chunks'}: chunks [{a0}, {b0}) and [{a1}, {b1}) overlap")
    return done


def _missing(done: Sequence[Tuple[int, int]], n: int, chunk_size: int) -> List[Tuple[int, int]]:
    """The chunks (of at most chunk_size flights) that cover [0, n) minus the chunks done."""
    todo, pos = [], 0
    for a, b in list(done) + [(n, n)]:
        for s in range(pos, a, chunk_size):
            todo.append((s, min(s + chunk_size, a)))
        pos = max(pos, b)
    return todo


def _chunk_path(out: Path, a: int, b: int, fmt: str) -> Path:
    return out / "chunks" / f"flights-{a:012d}-{b:012d}.{fmt}"


def _join(out: Path, chunks: Sequence[Tuple[int, int]], fmt: str) -> Path:
    """The chunks in flight order as one table file, streamed (one chunk in memory at a time)."""
    path = out / f"flights.{fmt}"
    tmp = path.with_name(path.name + ".tmp")
    if fmt == "parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        writer = None
        try:
            for a, b in chunks:
                t = pq.read_table(_chunk_path(out, a, b, fmt))
                if writer is None:
                    writer = pq.ParquetWriter(tmp, t.schema)
                writer.write_table(t.cast(writer.schema))
        finally:
            if writer is not None:
                writer.close()
    else:
        with open(tmp, "wb") as f:
            for j, (a, b) in enumerate(chunks):
                with open(_chunk_path(out, a, b, fmt), "rb") as c:
                    header = c.readline()
                    if j == 0:
                        f.write(header)
                    f.write(c.read())
    os.replace(tmp, path)
    return path
