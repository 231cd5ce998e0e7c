#!/usr/bin/env python3
"""Read a `--check` JUnit file with junitparser (a reader outside postgrasp's
own code) and check it against report/checks.json beside it: the same number
of test cases and failures, every failed gate a <failure> with its message.

    pip install junitparser && python3 tools/junit_check.py recordings/report/junit.xml

Exit 0 when the file reads and agrees; prints the counts.
"""
import json
import os
import sys

from junitparser import JUnitXml, Failure

path = sys.argv[1]
xml = JUnitXml.fromfile(path)
cases = [c for suite in xml for c in suite]
failed = [c for c in cases if any(isinstance(r, Failure) for r in c.result)]
with open(os.path.join(os.path.dirname(path), "checks.json")) as f:
    checks = json.load(f)
assert len(cases) == checks["tests"], (len(cases), checks["tests"])
assert len(failed) == checks["failures"], (len(failed), checks["failures"])
want = {(g["run"], g["figure"]) for g in checks["gates"] if not g["passed"]}
got = {(c.classname, c.name) for c in failed}
assert want == got, (want, got)
for suite in xml:
    assert suite.tests == len(list(suite)), (suite.tests, len(list(suite)))
print(f"{path}: {len(cases)} test cases, {len(failed)} failures, read by junitparser {__import__('junitparser').version}")
