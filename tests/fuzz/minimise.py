#!/usr/bin/env python3
"""Shrinks a failing fuzz scenario: drops threat and vehicle entries (one YAML line each, as
cti_fuzz writes them) while cti_fuzz --scenario still reports the same class and, with
--match, a message matching the regular expression.

  tests/fuzz/minimise.py build/tests/fuzz/cti_fuzz FAILING.yaml OUT.yaml [--match REGEX] [--frame FUNCTION] [--no-simulate]
                     [--timeout-s T] [--formulation NAME]
"""
import argparse
import re
import subprocess
import sys
import tempfile


def outcome(fuzz, text, extra):
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        f.write(text)
        path = f.name
    out = subprocess.run([fuzz, "--scenario", path, "--quiet", *extra], capture_output=True, text=True).stdout
    m = re.search(re.escape(path) + r" (\w+) \[file\]: (.*)", out)
    return (m.group(1), m.group(2)) if m else ("ok", "")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("fuzz")
    p.add_argument("scenario")
    p.add_argument("out")
    p.add_argument("--match", default="")
    p.add_argument("--no-simulate", action="store_true")
    p.add_argument("--frame", default="", help="a crash must show this function in gdb's top frames")
    p.add_argument("--timeout-s", default="", help="cti_fuzz's wall-clock limit per try (for timeouts)")
    p.add_argument("--formulation", default="", help="plan with this formulation (cti_fuzz --formulation)")
    a = p.parse_args()
    extra = ["--no-simulate"] if a.no_simulate else []
    if a.timeout_s:
        extra += ["--timeout-s", a.timeout_s]
    if a.formulation:
        extra += ["--formulation", a.formulation]
    lines = open(a.scenario).read().splitlines(keepends=True)
    want, message = outcome(a.fuzz, "".join(lines), extra)
    if want == "ok":
        sys.exit("the scenario does not fail")
    print(f"class {want}: {message[:200]}")

    def crash_frames(text):
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write(text)
        run = subprocess.run(["gdb", "-batch", "-ex", "run", "-ex", "bt 4", "--args", a.fuzz, "--scenario", f.name,
                              "--no-fork", *extra], capture_output=True, text=True).stdout
        return "\n".join(l for l in run.splitlines() if l.startswith("#"))

    def still_fails(candidate):
        cls, msg = outcome(a.fuzz, "".join(candidate), extra)
        if cls != want or re.search(a.match, msg) is None:
            return False
        return not a.frame or a.frame in crash_frames("".join(candidate))

    entry = lambda l: l.startswith("  - {")
    changed = True
    while changed:
        changed = False
        idx = [i for i, l in enumerate(lines) if entry(l)]
        chunk = max(1, len(idx) // 2)
        while chunk >= 1:
            for start in range(0, len(idx), chunk):
                drop = set(idx[start:start + chunk])
                candidate = [l for i, l in enumerate(lines) if i not in drop]
                if sum(entry(l) for l in candidate) and still_fails(candidate):
                    lines = candidate
                    changed = True
                    break
            else:
                chunk //= 2
                continue
            break
    open(a.out, "w").write("".join(lines))
    print(f"{sum(entry(l) for l in lines)} entries left: {a.out}")


if __name__ == "__main__":
    main()
