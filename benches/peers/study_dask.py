#!/usr/bin/env python3
"""A study on a Dask cluster against `railmodal study --jobs`, in one run.

Not run by CI; needs a release build of the command line and the Python
package built in release (`pip install ./python`), with pandas, dask and
distributed:

    python3 benches/peers/study_dask.py STUDY.ron [--railmodal target/release/railmodal]
        [--workers 2] [--partitions 16] [--runs 3]

Times `railmodal study STUDY.ron --jobs WORKERS` as a process (its CSV
written to a file) and `railmodal.Study.load(STUDY).partitions(P)` through
`dask.dataframe.from_delayed` on a `distributed.LocalCluster` of WORKERS
single-threaded worker processes (cluster start-up not counted, the
pickling of the study to the workers counted), and checks that both give
the same rows. Prints the medians and their ratio.
"""

import argparse
import io
import statistics
import subprocess
import tempfile
import time

import pandas


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("study")
    parser.add_argument("--railmodal", default="target/release/railmodal")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--partitions", type=int, default=16)
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()

    import dask
    import dask.dataframe
    import distributed

    import railmodal

    study = railmodal.Study.load(args.study)
    cli_times, dask_times = [], []
    with tempfile.TemporaryDirectory() as directory:
        table = f"{directory}/table.csv"
        for _ in range(args.runs):
            started = time.perf_counter()
            subprocess.run(
                [args.railmodal, "study", args.study, "--jobs", str(args.workers), "--output", table, "--quiet"],
                check=True,
            )
            cli_times.append(time.perf_counter() - started)
        with open(table) as file:
            printed = pandas.read_csv(io.StringIO(file.read()), keep_default_na=False, na_values=[""])
    with distributed.LocalCluster(
        n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster):
        meta = study.run(start=0, end=0)
        for _ in range(args.runs):
            started = time.perf_counter()
            pieces = [dask.delayed(study.run)(jobs=1, start=a, end=b) for a, b in study.partitions(args.partitions)]
            frame = dask.dataframe.from_delayed(pieces, meta=meta).compute().reset_index(drop=True)
            dask_times.append(time.perf_counter() - started)
    assert len(frame) == len(printed) == len(study)
    for name in frame.columns:
        ours = [None if pandas.isna(x) else x for x in frame[name]]
        theirs = [None if pandas.isna(x) else x for x in printed[name]]
        assert ours == theirs, name
    cli, cluster_time = statistics.median(cli_times), statistics.median(dask_times)
    print(f"{len(study)} configurations, {args.workers} workers")
    print(f"railmodal study --jobs {args.workers}: {cli:.2f} s (median of {args.runs})")
    print(f"Dask LocalCluster, {args.partitions} partitions: {cluster_time:.2f} s (median of {args.runs})")
    print(f"Dask / CLI: {cluster_time / cli:.3f}; the same rows")


if __name__ == "__main__":
    main()
