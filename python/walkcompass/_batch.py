"""walkcompass.batch: many recordings at once, locally or on a Dask distributed cluster."""
import os

import pandas as pd

from ._errors import InputError


def _run_one(path, settings):
    # Imported here: on a Dask worker this is the first walkcompass code that runs.
    from . import run
    return run(path, **settings)


def _run_safe(path, settings):
    try:
        return path, _run_one(path, settings), None
    except (InputError, ValueError, OSError, RuntimeError) as e:
        return path, None, e


def batch(paths, client=None, *, errors="raise", **settings):
    """Runs :func:`walkcompass.run` on every recording in ``paths``.

    ``client``: a ``dask.distributed.Client``; then each recording is one task on its cluster
    (the workers need the walkcompass package and read the paths themselves: give paths they
    can see, e.g. on a shared file system). Without a client the recordings run here, one after
    the other.

    ``errors``: "raise" (the first recording that cannot be read raises its
    :class:`InputError`) or "skip" (it is left out and listed in the result's
    ``attrs["failed"]``: path -> message).

    ``settings``: as :func:`walkcompass.run`, the same for every recording (checked before
    anything runs: an unknown or out-of-range one raises :class:`SettingError`).

    Returns one DataFrame: a ``path`` column, then :func:`walkcompass.run`'s columns, the
    recordings in the order of ``paths``.
    """
    from . import STEP_COLUMNS, _walkcompass
    if errors not in ("raise", "skip"):
        raise ValueError(f"errors must be 'raise' or 'skip', not {errors!r}")
    _walkcompass.check_settings(settings)
    paths = [os.fspath(p) for p in paths]
    task = _run_one if errors == "raise" else _run_safe
    if client is None:
        results = [task(p, settings) for p in paths]
    else:
        futures = client.map(task, paths, settings=settings, pure=False)
        results = client.gather(futures)
    frames, failed = [], {}
    for path, result in zip(paths, results):
        if errors == "skip":
            _, result, error = result
            if error is not None:
                failed[path] = str(error)
                continue
        frames.append(result.assign(path=path)[["path", *STEP_COLUMNS]])
    out = (pd.concat(frames, ignore_index=True) if frames
           else pd.DataFrame(columns=["path", *STEP_COLUMNS]))
    out.attrs["failed"] = failed
    return out
