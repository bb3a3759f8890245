"""One Snakemake job's log: `logging` records to its file, a failure's traceback too."""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Iterator

__all__ = ["logged_job"]

FORMAT = "%(asctime)s %(levelname)s %(name)s: %(message)s"


@contextlib.contextmanager
def logged_job(log_path: str | os.PathLike, rule: str) -> Iterator[logging.Logger]:
    """Send this process's log records to `log_path`; on an exception, log its
    traceback there (Snakemake shows the log of a failed job) and re-raise."""
    logging.basicConfig(filename=log_path, filemode="w", level=logging.INFO, format=FORMAT,
                        force=True)  # fmt: skip
    try:
        yield logging.getLogger(rule)
    except Exception:
        logging.exception("rule %s failed", rule)
        raise
