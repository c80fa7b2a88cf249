#!/usr/bin/python3
"""compare_run.py REF_DIR NEW_DIR: two `pivotal run` output directories written to the same
path (messages name it). trace.csv, plan.csv, margins.csv, residuals.csv byte-identical after
dropping the columns added by issue 10 (phase); summary.json equal after dropping timing keys
(wall_s, realtime_factor, timing_s) and the keys added by issue 10. Exit 0 when identical."""
import json, sys, os
ref, new = sys.argv[1], sys.argv[2]
NEW_COLUMNS = {"phase"}
TIMING = {"wall_s", "realtime_factor", "timing_s"}
NEW_KEYS = {"phases", "ignored_inputs", "robot_profile"}
ok = True
def csv_lines(path):
    with open(path) as f:
        lines = f.read().split("\n")
    head = lines[0].split(",")
    keep = [i for i, h in enumerate(head) if h not in NEW_COLUMNS]
    return [",".join(l.split(",")[i] for i in keep) if l else l for l in lines]
for name in ["trace.csv", "plan.csv", "margins.csv", "residuals.csv"]:
    a, b = os.path.join(ref, name), os.path.join(new, name)
    if not os.path.exists(a):
        continue
    if csv_lines(a) != csv_lines(b):
        ok = False
        la, lb = csv_lines(a), csv_lines(b)
        first = next((i for i in range(min(len(la), len(lb))) if la[i] != lb[i]), min(len(la), len(lb)))
        print(f"DIFF {name}: first differing line {first + 1} ({len(la)} vs {len(lb)} lines)")
    else:
        print(f"same {name}")
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in TIMING and k not in NEW_KEYS}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
def diff(a, b, path=""):
    if type(a) != type(b):
        print(f"  {path}: {a!r} vs {b!r}"); return
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b: print(f"  {path}/{k}: only in {'new' if k in b else 'ref'}")
            else: diff(a[k], b[k], path + "/" + k)
    elif isinstance(a, list):
        if len(a) != len(b): print(f"  {path}: length {len(a)} vs {len(b)}")
        for i, (u, v) in enumerate(zip(a, b)): diff(u, v, f"{path}[{i}]")
    elif a != b:
        print(f"  {path}: {a!r} vs {b!r}")
sa = strip(json.load(open(os.path.join(ref, "summary.json"))))
sb = strip(json.load(open(os.path.join(new, "summary.json"))))
if sa != sb:
    ok = False
    print("DIFF summary.json:"); diff(sa, sb)
else:
    print("same summary.json (timing keys wall_s, realtime_factor, timing_s and the new keys phases/ignored_inputs/robot_profile dropped)")
print("IDENTICAL" if ok else "DIFFERENT")
sys.exit(0 if ok else 1)
