#!/usr/bin/env python3
"""The seed's statements on its two sheet scenes judged over an ensemble: k of n members.

The criteria and the reading are icepd.statements'. Reads each member's load.csv, summary.json (and for the cylinder cracks.csv) of an ensemble folder
(the output of `icepd -scene cylinder_penetration -ensemble_size N`, or of submarine_surfacing),
and for each statement of the seed's text on its Figs. 5 and 6 (the cylinder) or 8 and 9 (SUBOFF's
three stages) prints the members' values (median [min - max]) and how many members satisfy it, by
a criterion stated beside it.  The scene is the members' summary.json's.  Writes the table to
ENSEMBLE/paper_statements.md and the numbers to ENSEMBLE/paper_statements.json.

    python3 bench/studies/paper_statements.py output/paper_cylinder_ensemble
    python3 bench/studies/paper_statements.py output/paper_suboff_ensemble
"""
import argparse, json, os, sys

from icepd.statements import judge


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("ensemble")
    a = ap.parse_args()
    res = judge(a.ensemble)
    if res is None:
        sys.exit("paper_statements: no finished member (member_k/summary.json) in %s" % a.ensemble)
    out, text = res
    print(text)
    open(os.path.join(a.ensemble, "paper_statements.md"), "w").write(text)
    json.dump(out, open(os.path.join(a.ensemble, "paper_statements.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
