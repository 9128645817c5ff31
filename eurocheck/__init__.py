"""eurocheck: dynamic analysis of railway bridges and their Eurocode compliance."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("eurocheck")
except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
    __version__ = "0.0.0+unknown"

#: The output formats of ``eurocheck CASE.yaml --format`` (see docs/user-guide.md, outputs).
OUTPUT_FORMATS = ("pdf", "html", "json", "csv")

__all__ = ["OUTPUT_FORMATS", "__version__"]
