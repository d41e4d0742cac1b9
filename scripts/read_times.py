"""Read times of a dataset's runs and histories tables by DuckDB and polars (the best of a few
reads), for docs/performance.md: many small parts against the same dataset compacted.

usage: target/pyenv/bin/python scripts/read_times.py DIR [DIR ...]
"""
import sys, time
import duckdb, polars as pl

def best(f, n=3):
    t = []
    for _ in range(n):
        t0 = time.perf_counter(); f(); t.append(time.perf_counter() - t0)
    return min(t)

for d in sys.argv[1:]:
    runs, hist = f"{d}/runs/*.parquet", f"{d}/histories/*.parquet"
    import glob
    nfiles = len(glob.glob(runs)) + len(glob.glob(hist))
    r = {
        "duckdb runs": best(lambda: duckdb.sql(f"select * from '{runs}'").fetchall()),
        "polars runs": best(lambda: pl.read_parquet(runs)),
        "duckdb histories": best(lambda: duckdb.sql(f"select count(*), avg(y_m) from '{hist}'").fetchall()),
        "polars histories": best(lambda: pl.read_parquet(hist)),
    }
    print(f"{d}: {nfiles} files; " + ", ".join(f"{k} {v:.3f} s" for k, v in r.items()))
