# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
#
# Reads the pipe tables of a markdown file (the REFERENCE.md figures the benchmarks compare
# with), so that the benchmarks parse the published numbers at run time instead of copying them.
import os
import re


def table_rows(path):
    """Every data row of every table in `path`, as {lower-cased header: cell text}.

    A table starts at a line beginning with '|' (its header), the |---| separator is skipped, and
    it ends at the first line that does not begin with '|'. A missing file gives no rows.
    """
    return [row for _, row in headed_table_rows(path)]


def headed_table_rows(path):
    """As table_rows, each row paired with the text of the last '#' heading above its table."""
    if not os.path.exists(path):
        return []
    rows = []
    header = None
    heading = ""
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if line.startswith("#"):
                heading = line.lstrip("#").strip()
            if not line.startswith("|"):
                header = None
                continue
            cells = [c.strip() for c in line.strip("|").split("|")]
            if header is None:
                header = [c.lower() for c in cells]
                continue
            if all(re.fullmatch(r":?-+:?", c) for c in cells):
                continue
            rows.append((heading, dict(zip(header, cells))))
    return rows
