#!/usr/bin/python3
"""compare_run.py REF_DIR NEW_DIR [--ignore KEY ...]: two output directories of one command
(`pivotal run`, `simulate`, ...) written to the same --out path (messages name it), e.g. by
running the old binary, moving its directory aside, then the new one.

Every CSV file of REF_DIR must be byte-identical in NEW_DIR; summary.json equal as JSON once
the keys that measure the machine rather than the run are dropped (wall_s, wall_s_by_phase,
realtime_factor, timing_s) and any --ignore KEY (a key name, dropped wherever it occurs).
Prints each difference and IDENTICAL or DIFFERENT; exit 0 when identical."""
import json
import os
import sys

TIMING = {"wall_s", "wall_s_by_phase", "realtime_factor", "timing_s"}


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    ref, new = argv[1], argv[2]
    ignored = set(TIMING)
    rest = argv[3:]
    while rest:
        if rest[0] != "--ignore" or len(rest) < 2:
            print(__doc__)
            return 2
        ignored.add(rest[1])
        rest = rest[2:]
    ok = True
    for name in sorted(os.listdir(ref)):
        if not name.endswith(".csv"):
            continue
        a, b = os.path.join(ref, name), os.path.join(new, name)
        if not os.path.exists(b):
            ok = False
            print(f"MISSING {name} in {new}")
            continue
        with open(a, "rb") as fa, open(b, "rb") as fb:
            la, lb = fa.read().split(b"\n"), fb.read().split(b"\n")
        if la != lb:
            ok = False
            first = next((i for i in range(min(len(la), len(lb))) if la[i] != lb[i]), min(len(la), len(lb)))
            print(f"DIFF {name}: first differing line {first + 1} ({len(la)} vs {len(lb)} lines)")
        else:
            print(f"same {name}")

    def strip(x):
        if isinstance(x, dict):
            return {k: strip(v) for k, v in x.items() if k not in ignored}
        if isinstance(x, list):
            return [strip(v) for v in x]
        return x

    def diff(a, b, path=""):
        if type(a) != type(b):
            print(f"  {path}: {a!r} vs {b!r}")
        elif isinstance(a, dict):
            for k in sorted(set(a) | set(b)):
                if k not in a or k not in b:
                    print(f"  {path}/{k}: only in {'new' if k in b else 'ref'}")
                else:
                    diff(a[k], b[k], path + "/" + k)
        elif isinstance(a, list):
            if len(a) != len(b):
                print(f"  {path}: length {len(a)} vs {len(b)}")
            for i, (u, v) in enumerate(zip(a, b)):
                diff(u, v, f"{path}[{i}]")
        elif a != b:
            print(f"  {path}: {a!r} vs {b!r}")

    with open(os.path.join(ref, "summary.json")) as f:
        sa = strip(json.load(f))
    with open(os.path.join(new, "summary.json")) as f:
        sb = strip(json.load(f))
    if sa != sb:
        ok = False
        print("DIFF summary.json:")
        diff(sa, sb)
    else:
        print(f"same summary.json (dropped: {', '.join(sorted(ignored))})")
    print("IDENTICAL" if ok else "DIFFERENT")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
