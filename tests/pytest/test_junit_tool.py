# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""tools/junit.py: the verdict's JUnit files written, counted and explained."""
import os
import subprocess
import sys

TOOL = os.path.join(os.path.dirname(__file__), "..", "..", "tools", "junit.py")


def junit(*args):
    return subprocess.run([sys.executable, TOOL] + list(args), capture_output=True, text=True,
                          check=True).stdout


def test_failures_names_each_failing_case_with_its_message(tmp_path):
    junit("write", str(tmp_path / "a" / "ok.xml"), "lint", "flake8", "pass")
    junit("write", str(tmp_path / "b" / "bad.xml"), "rostest", "e2e_gap", "fail",
          "stopped 2.5 m short of the row end\nsecond line")
    out = junit("failures", str(tmp_path))
    assert "FAILED b/bad.xml: e2e_gap" in out
    assert "stopped 2.5 m short of the row end" in out
    assert "second line" in out
    assert "flake8" not in out
    assert junit("count", str(tmp_path / "b" / "bad.xml")).strip() == "1"


def test_failures_is_silent_when_all_pass(tmp_path):
    junit("write", str(tmp_path / "ok.xml"), "lint", "licence", "pass")
    assert junit("failures", str(tmp_path)) == ""


def test_summary_counts_failures_and_errors(tmp_path):
    results = tmp_path / "results.txt"
    results.write_text("Summary: 10 tests, 1 errors, 2 failures, 1 skipped\n")
    assert junit("summary", str(results)).strip() == "6 passed, 3 failed, 1 skipped"
    results.write_text("nothing here\n")
    assert junit("summary", str(results)).strip() == "0 passed, 1 failed"
