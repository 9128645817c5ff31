"""eurocheck: dynamic analysis of railway bridges and their Eurocode compliance."""

import time
from importlib.metadata import PackageNotFoundError, version

#: ``time.perf_counter()`` when the package was first imported (the start of a command, for the
#: time split ``eurocheck CASE --timings`` prints)
IMPORTED_AT = time.perf_counter()

try:
    __version__ = version("eurocheck")
except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
    __version__ = "0.0.0+unknown"

#: The output formats of ``eurocheck CASE.yaml --format`` (see docs/user-guide.md, outputs).
OUTPUT_FORMATS = ("pdf", "html", "json", "csv")

__all__ = ["IMPORTED_AT", "OUTPUT_FORMATS", "__version__"]
