"""numba's compiled kernels, cached on disk under a key of the code they were made from.

numba keys a cached function by its own source file's time stamp and size alone. The
fast solver's kernel inlines the model's compiled helpers (`model/`: shape functions,
roughness, contact law), so after a change to one of those — an upgrade, an edit, a
checkout — the kernel would load from the cache as it was compiled before, without a
word. Every kernel's cache therefore lives in a directory of its own key
(`cache_dir`): the package version, numba's version and a sha256 of every source file
of `model/` and `solver/`, where all the compiled code lives. Another key is another
directory, so a changed helper recompiles every kernel once (about ten seconds).

The key's directory lies under `$NUMBA_CACHE_DIR` when it is set, else under the
package's own `__pycache__/numba` when that is writable, else under the user's cache
(`$XDG_CACHE_HOME/corrugation/numba`, `~/.cache/...`). In the package's own directory
only the few newest keys are kept.
"""

from __future__ import annotations

import hashlib
import os
import shutil
from pathlib import Path

import numba as nb

from corrugation._version import __version__

__all__ = ["cache_dir", "kernel_key", "njit"]

PACKAGE = Path(__file__).resolve().parent
KERNEL_PACKAGES = ("model", "solver")
KEPT_KEYS = 4


def kernel_key() -> str:
    """`<package version>-<16 hex>`: the hash covers numba's version, this module and
    every source file of the compiled packages, by path and content."""
    digest = hashlib.sha256(f"numba {nb.__version__}\n".encode())
    files = [
        Path(__file__),
        *sorted(p for d in KERNEL_PACKAGES for p in (PACKAGE / d).glob("*.py")),
    ]
    for path in files:
        digest.update(path.relative_to(PACKAGE).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return f"{__version__}-{digest.hexdigest()[:16]}"


def _writable(directory: Path) -> bool:
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return os.access(directory, os.W_OK)


def _base(user_dir: str) -> tuple[Path, bool]:
    """Where the keys' directories go, and whether it is the package's own."""
    if user_dir:
        return Path(user_dir), False
    own = PACKAGE / "__pycache__" / "numba"
    if _writable(own):
        return own, True
    home = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(home) / "corrugation" / "numba", False


def _prune(base: Path, keep: Path) -> None:
    """The package's own cache keeps only its `KEPT_KEYS` newest keys (one per edit of
    the kernels' sources in a working copy would pile up)."""
    others = sorted(
        (p for p in base.iterdir() if p.is_dir() and p != keep),
        key=lambda p: p.stat().st_mtime,
        reverse=True,
    )
    for old in others[KEPT_KEYS - 1 :]:
        shutil.rmtree(old, ignore_errors=True)


_USER_CACHE_DIR = nb.config.CACHE_DIR  # $NUMBA_CACHE_DIR; "" when unset


def cache_dir(user_dir: str | None = None) -> Path:
    """The directory of this code's compiled kernels (made if missing), under
    `user_dir` (default `$NUMBA_CACHE_DIR`, see the module's docstring)."""
    base, own = _base(_USER_CACHE_DIR if user_dir is None else user_dir)
    path = base / kernel_key()
    if not path.is_dir():  # a new key: the only time older ones can pile up
        path.mkdir(parents=True, exist_ok=True)
        if own:
            _prune(base, path)
    return path


# Before any kernel is decorated: numba picks a function's cache directory then.
nb.config.CACHE_DIR = str(cache_dir())


def njit(function=None, **options):
    """`numba.njit` with the on-disk cache, in this code's key directory."""
    options.setdefault("cache", True)
    options.setdefault("error_model", "numpy")
    return nb.njit(function, **options) if function is not None else nb.njit(**options)
