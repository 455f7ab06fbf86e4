#!/usr/bin/env python3
"""Merges JUnit XML files (e.g. the shards of `vkcurves test DIR --shard I/N --junit F`)
into one: every <testsuite> of every input under one <testsuites>, whose tests, failures,
errors and time are the sums. Python's standard library only.

    python3 scripts/merge-junit.py merged.xml shard-1.xml shard-2.xml ...
"""
import sys
import xml.etree.ElementTree as ET


def main(argv):
    if len(argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out, inputs = argv[1], argv[2:]
    merged = ET.Element("testsuites", name="vkcurves test")
    totals = {"tests": 0, "failures": 0, "errors": 0}
    time = 0.0
    for path in inputs:
        root = ET.parse(path).getroot()
        suites = [root] if root.tag == "testsuite" else root.findall("testsuite")
        for suite in suites:
            merged.append(suite)
            for key in totals:
                totals[key] += int(suite.get(key, "0"))
            time += float(suite.get("time", "0"))
    for key, value in totals.items():
        merged.set(key, str(value))
    merged.set("time", f"{time:.3f}")
    ET.ElementTree(merged).write(out, encoding="UTF-8", xml_declaration=True)
    print(f"{out}: {totals['tests']} tests, {totals['failures']} failures, "
          f"{totals['errors']} errors from {len(inputs)} files")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
