#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Writes or reads JUnit XML so that every check lands in catkin_test_results.

  junit.py write OUT.xml SUITE CASE (pass|fail) [MESSAGE]
      one test case; a failing case carries MESSAGE.
  junit.py count OUT.xml
      prints the number of test cases in a JUnit file (0 if unreadable).
  junit.py summary RESULTS.txt
      from catkin_test_results' output, the closing line
      'N passed, N failed[, N skipped]' ('0 passed, 1 failed' without one).
  junit.py failures RESULTS_DIR
      each failing or erroring test case under RESULTS_DIR with the first
      lines of its message, so that a log's tail says why.
"""
import os
import re
import sys
import xml.etree.ElementTree as ET
from xml.sax.saxutils import escape, quoteattr


def write(out, suite, case, verdict, message=""):
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    body = ""
    failures = 0
    if verdict != "pass":
        failures = 1
        body = "<failure message=%s>%s</failure>" % (quoteattr(message[:200]), escape(message))
    with open(out, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        f.write('<testsuite name=%s tests="1" failures="%d" errors="0" skipped="0">\n'
                % (quoteattr(suite), failures))
        f.write('  <testcase classname=%s name=%s>%s</testcase>\n</testsuite>\n'
                % (quoteattr(suite), quoteattr(case), body))


def cases(path):
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError):
        return None
    return list(root.iter("testcase"))


def summary(path):
    """The plain closing line from catkin_test_results' 'Summary:' line."""
    m = re.search(r"Summary: (\d+) tests, (\d+) errors, (\d+) failures, (\d+) skipped",
                  open(path).read())
    if not m:
        return "0 passed, 1 failed"
    tests, errors, failures, skipped = map(int, m.groups())
    line = "%d passed, %d failed" % (tests - errors - failures - skipped, errors + failures)
    return line + (", %d skipped" % skipped if skipped else "")


def failures(results_dir, lines=6):
    """Prints 'FAILED file: case' and up to lines lines of the message of
    every failing test case in the JUnit files under results_dir."""
    for root, _, files in sorted(os.walk(results_dir)):
        for name in sorted(files):
            if not name.endswith(".xml"):
                continue
            path = os.path.join(root, name)
            for tc in cases(path) or []:
                for bad in list(tc.iter("failure")) + list(tc.iter("error")):
                    message, body = bad.get("message") or "", bad.text or ""
                    # the message is usually the body's first line again
                    text = body if message.strip() and message.strip() in body else \
                        message + "\n" + body
                    body = [ln for ln in text.strip().splitlines() if ln.strip()][:lines]
                    print("FAILED %s: %s" % (os.path.relpath(path, results_dir),
                                             tc.get("name")))
                    for ln in body:
                        print("    " + ln[:300])


def main(argv):
    if len(argv) >= 5 and argv[1] == "write":
        write(argv[2], argv[3], argv[4], argv[5] if len(argv) > 5 else "fail",
              argv[6] if len(argv) > 6 else "")
        return 0
    if len(argv) == 3 and argv[1] == "count":
        tcs = cases(argv[2])
        print(0 if tcs is None else len(tcs))
        return 0
    if len(argv) == 3 and argv[1] == "failures":
        failures(argv[2])
        return 0
    if len(argv) == 3 and argv[1] == "summary":
        print(summary(argv[2]))
        return 0
    sys.stderr.write(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
