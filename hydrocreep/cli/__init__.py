"""The ``hydrocreep`` command line: a thin layer over the library and the reporters."""

import os

# The command line uses no pydantic plugins; skipping their discovery (a scan of every
# installed package's metadata) saves start-up time. A library user's setting is kept.
os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
# Its arrays are a point's or a folder's, never a matrix worth threads: OpenBLAS starting its
# thread pool when numpy loads cost 0.13 s CPU at every start (a tenth of a judge of one spec,
# benchmarks/run.py). A user's setting is kept; the Dask workers of a study inherit it.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
