#!/usr/bin/env python3
"""Prints the claims of several `apfsim reproduce` directories side by side
as one Markdown table (the README's "Reproduction study" table):

    tools/claims_table.py runs/repro-velocity runs/repro-velocity_correction ...
    tools/claims_table.py default=runs/repro-a "yaw fixed=runs/repro-b"   (column labels)

A column is headed by its command, or by LABEL when given as LABEL=DIR.
Each cell is "holds_in/runs" with the median [min, max] of the figure the
claim checks; a reproduced claim is marked "yes".
"""
import json
import os
import sys


def main(dirs):
    docs, labels = [], []
    for arg in dirs:
        label, _, d = arg.rpartition("=")
        with open(os.path.join(d, "reproduction.json")) as f:
            docs.append(json.load(f))
        labels.append(label or "`%s`" % docs[-1]["command"])
    if not docs:
        sys.exit("usage: tools/claims_table.py DIR...")
    head = "| claim | figure | " + " | ".join(labels) + " |"
    print(head)
    print("|---|---|" + "---|" * len(docs))
    ids = [c["id"] for c in docs[0]["claims"]]
    for i, cid in enumerate(ids):
        c0 = docs[0]["claims"][i]
        cells = []
        for d in docs:
            c = next(x for x in d["claims"] if x["id"] == cid)
            m = c["measured"]
            fig = "null" if m["median"] is None else "%.2f [%.2f, %.2f]" % (m["median"], m["min"], m["max"])
            cells.append("%s %d/%d, %s" % ("**yes**" if c["holds"] else "no", c["holds_in"], c["runs"], fig))
        print("| `%s` | `%s` | %s |" % (cid, c0["measured"]["figure"], " | ".join(cells)))
    print("| **reproduced** | | " + " | ".join("**%d of %d**" % (sum(c["holds"] for c in d["claims"]), len(d["claims"])) for d in docs) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
