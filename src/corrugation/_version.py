"""The installed package's version, apart from the package itself: the compiled
kernels' cache key (`corrugation.jit`) needs it while the package is still importing."""

from importlib.metadata import PackageNotFoundError, version

__all__ = ["__version__"]

try:
    __version__ = version("corrugation")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"
