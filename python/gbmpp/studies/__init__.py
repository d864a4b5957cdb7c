"""Many specimens: sweeps over rocks and seeds on a process pool or a Dask cluster, the
heterogeneity study's sweep files and summaries, calibration against laboratory targets."""
