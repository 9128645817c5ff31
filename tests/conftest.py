"""Shared fixtures, and the rule that a CI run proves every test ran.

With ``CI`` set (as ``.ci/run`` runs), a skipped test fails the session: a test that skips on a
fresh machine is a test that never runs.
"""

from __future__ import annotations

import os

import pytest

from eurocheck.checks import RuleSet, load_ruleset

_skipped: list[str] = []


@pytest.fixture(scope="session")
def rules() -> RuleSet:
    """The shipped rule set (no annex, no overlays), loaded once per test session."""
    return load_ruleset()


def pytest_runtest_logreport(report: pytest.TestReport) -> None:
    if report.skipped and not hasattr(report, "wasxfail"):
        _skipped.append(report.nodeid)


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    if hasattr(session.config, "workerinput"):  # an xdist worker: the controller decides
        return
    if os.environ.get("CI") and _skipped and exitstatus == 0:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def pytest_terminal_summary(terminalreporter, exitstatus: int, config: pytest.Config) -> None:
    if os.environ.get("CI") and _skipped and not hasattr(config, "workerinput"):
        terminalreporter.write_line(
            f"CI: {len(_skipped)} test(s) skipped; a skipped test fails a CI run: "
            + ", ".join(_skipped[:10]),
            red=True,
        )
