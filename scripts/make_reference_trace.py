#!/usr/bin/env python3
"""Writes the regression reference trace (tests/data/paper_reference_trace.csv) from a
simulated paper trace: the columns that `pivotal validate` compares or derives its
signals from (tests/data/paper_regression.yaml), every row, 9 significant digits (1e-9 of
a value: far below the tolerances, which start at 1e-4 m).

  build/app/pivotal simulate paper --out /tmp/paper
  scripts/make_reference_trace.py /tmp/paper/trace.csv tests/data/paper_reference_trace.csv

Regenerate it (and say why in the commit) when a change to the model or the controllers
is meant to change the paper run."""
import csv
import sys

KEEP = (["t", "phase", "waist_x", "zmp_x", "zmp_y"]
        + ["obj_" + c for c in ("x", "y", "z", "qw", "qx", "qy", "qz")]
        + [h + c for h in ("rh_", "lh_") for c in ("x", "y", "z", "fx", "fy", "fz", "tx", "ty", "tz")]
        + ["fo_fx", "fo_fy", "fo_fz", "com_x", "com_y", "com_z", "com_Lx", "com_Ly", "com_Lz", "vtx_x", "vtx_y", "vtx_z"]
        + [f + c for f in ("lf_", "rf_") for c in ("x", "y", "yaw", "contact")])


def main(src, dst):
    with open(src, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    missing = [c for c in KEEP if c not in header]
    if missing:
        sys.exit(f"{src}: missing columns {missing}")
    idx = [header.index(c) for c in KEEP]
    with open(dst, "w", newline="") as f:
        f.write(",".join(KEEP) + "\n")
        for r in rows[1:]:
            f.write(",".join(format(float(r[i]), ".9g") for i in idx) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
