"""Batch analysis: mass properties of many files, one row each, on a Dask cluster.

Modules
-------
``files``
    PATH... (files, folders, globs) expanded into the files meshtumble reads; their sha256.
``table``
    Flattened rows (the ``analyze --json`` keys), written to ``.parquet`` or ``.csv`` by suffix,
    atomically; read back for a resumed batch.
``cluster``
    A local Dask cluster (processes, one thread each) or a client of an existing scheduler.
``run``
    :func:`~meshtumble.batch.run.run_batch`: the files analyzed as Dask tasks (retried when a
    worker dies), each a row whatever happens, checkpointed as they complete.

Nothing here is imported by ``meshtumble --help``; dask and pyarrow are imported on first use.
"""
