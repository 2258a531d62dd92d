#!/usr/bin/env python3
"""Measures how smoothly mission replays play in headless chromium, and writes a table.

    scripts/replay_frame_rate.py [--cti build/experiments/cti] [--out results/replay]
                                 [--work DIR] [--seconds 8]

Flies two missions with `cti run` (the paper's lab mission and experiments/configs/
replay_large.yaml: 100 vehicles, 2,000 threats, an hour at 10 Hz), opens each case's
replay.html, and per playback speed plays it for --seconds of wall time while the page records
the time stamp of every animation frame and the time each frame took to draw. Also: the file's
size, the samples it holds, the time from navigation to the first frame, and the time of a
seek to a random moment (which redraws every track from the start). Any console message of
level warning or above fails the run. Writes frame_rate.md and frame_rate.json to --out.
"""
import argparse
import datetime
import glob
import json
import os
import platform
import random
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "browser"))
import webdriver  # noqa: E402

# Each experiment's first representative case is replayed.
MISSIONS = [("magicc_lab", "experiments/configs/magicc_lab.yaml"),
            ("replay_large", "experiments/configs/replay_large.yaml")]


def percentile(xs, p):
    xs = sorted(xs)
    if not xs:
        return float("nan")
    k = min(len(xs) - 1, max(0, round(p / 100 * (len(xs) - 1))))
    return xs[k]


def measure(page, speeds, seconds):
    rows = []
    with webdriver.Browser(width=1400, height=900) as b:
        b.open(page)
        b.wait_for("window.ctiReplay && window.ctiReplay.ready", timeout=120)
        errors = [e["message"] for e in b.console() if e["level"] in ("SEVERE", "WARNING")]
        if errors:
            raise RuntimeError(f"{page}: console: {errors}")
        info = b.run("return {load_ms: window.ctiReplay.loadMs, samples: window.ctiReplay.samples(),"
                     " end: window.ctiReplay.endTime};")
        rng = random.Random(1)
        seeks = []
        for _ in range(10):
            t = rng.uniform(0, info["end"])
            ms = b.run("window.ctiReplay.seek(0); const a = performance.now();"
                       " window.ctiReplay.seek(arguments[0]); return performance.now() - a;", t)
            seeks.append(ms)
        for speed in speeds:
            b.run("window.ctiReplay.seek(0); window.ctiReplay.setSpeed(arguments[0]);"
                  " window.ctiReplay.resetStats(); window.ctiReplay.play();", speed)
            # WebDriver passes the callback last.
            st = b.run_async("const done = arguments[arguments.length - 1]; setTimeout(() => {"
                             " window.ctiReplay.pause(); done(window.ctiReplay.stats()); }, arguments[0]);",
                             int(seconds * 1000))
            at = st["frameAt"]
            gaps = [b2 - a2 for a2, b2 in zip(at, at[1:])]
            span_s = (at[-1] - at[0]) / 1000 if len(at) > 1 else float("nan")
            rows.append({
                "speed": speed,
                "frames": len(at),
                "fps": (len(at) - 1) / span_s if span_s > 0 else float("nan"),
                "gap_p50_ms": percentile(gaps, 50),
                "gap_p99_ms": percentile(gaps, 99),
                "gap_max_ms": max(gaps) if gaps else float("nan"),
                "draw_p50_ms": percentile(st["drawMs"], 50),
                "draw_p95_ms": percentile(st["drawMs"], 95),
                "draw_max_ms": max(st["drawMs"]) if st["drawMs"] else float("nan"),
                "mission_s_played": min(info["end"], speed * span_s),
            })
        errors = [e["message"] for e in b.console() if e["level"] in ("SEVERE", "WARNING")]
        if errors:
            raise RuntimeError(f"{page}: console: {errors}")
        version = b.run("return navigator.userAgent;")
    return info, seeks, rows, version


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cti", default=os.path.join(ROOT, "build", "experiments", "cti"))
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "replay"))
    ap.add_argument("--work", default=None, help="folder for the runs (default: a temporary one)")
    ap.add_argument("--seconds", type=float, default=8.0)
    ap.add_argument("--reuse", action="store_true", help="replay the runs already in --work instead of running them")
    a = ap.parse_args()
    if not webdriver.find_browser():
        sys.exit("chromium and chromedriver are not installed (scripts/setup.sh installs them)")
    work = a.work or tempfile.mkdtemp(prefix="cti-replay-bench-")
    results = []
    for name, config in MISSIONS:
        out = os.path.join(work, name)
        if not os.path.exists(os.path.join(out, "runs.jsonl")) or not a.reuse:
            subprocess.run([a.cti, "run", os.path.join(ROOT, config), "--out", out, "--force", "--no-figures"],
                           check=True, stdout=subprocess.DEVNULL)
        pages = sorted(glob.glob(os.path.join(out, "cases", "*", "replay.html")))
        if not pages:
            sys.exit(f"{out}: no cases/*/replay.html")
        page = pages[0]
        size = os.path.getsize(page)
        with open(os.path.join(os.path.dirname(page), "summary.json")) as f:
            flight = json.load(f)
        speeds = [10, 60, 300] if flight["end_time"] > 600 else [1, 10, 50]
        info, seeks, rows, agent = measure(page, speeds, a.seconds)
        results.append({"mission": name, "config": config, "bytes": size, "samples": info["samples"],
                        "vehicles": len(flight["vehicles"]), "threats": len(flight["threats"]),
                        "end_time_s": flight["end_time"], "control_rate_hz": flight["control_rate_hz"],
                        "load_ms": info["load_ms"], "seek_ms_mean": statistics.mean(seeks),
                        "seek_ms_max": max(seeks), "playback": rows})
        print(f"{name}: {size / 1e6:.2f} MB, {info['samples']} samples, load {info['load_ms']:.0f} ms, "
              f"seek {statistics.mean(seeks):.1f} ms mean; " +
              "; ".join(f"{r['speed']}x {r['fps']:.1f} fps (draw p95 {r['draw_p95_ms']:.2f} ms)" for r in rows))

    meta = {"date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            "host": platform.node(), "cpus": os.cpu_count(), "browser": agent,
            "cti": subprocess.run([a.cti, "--version"], capture_output=True, text=True).stdout.strip(),
            "window": "1400 x 900 CSS px, device scale 1, headless, software rendering (no GPU)",
            "seconds_per_speed": a.seconds}
    os.makedirs(a.out, exist_ok=True)
    doc = {"meta": meta, "missions": results}
    tmp = os.path.join(a.out, ".frame_rate.json.tmp")
    with open(tmp, "w") as f:
        json.dump(doc, f, indent=2)
    os.replace(tmp, os.path.join(a.out, "frame_rate.json"))

    md = ["# Replay frame rate", "",
          "Generated by `scripts/replay_frame_rate.py`: each mission flown with `cti run`, its `replay.html`",
          f"opened in headless chromium and played for {a.seconds:g} s of wall time per speed. fps counts the",
          "animation frames the page drew while playing; draw is the page's own time per frame (JavaScript",
          "and canvas calls); gap is the time between frames. A seek redraws every track from the start.", "",
          f"{meta['date']}, {meta['host']} ({meta['cpus']} cores), {meta['cti']}, {meta['window']}.",
          f"Browser: {agent}.", "",
          "| mission | vehicles | threats | flight (s) | samples | file (MB) | load (ms) | seek mean / max (ms) |",
          "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        md.append(f"| {r['mission']} | {r['vehicles']} | {r['threats']} | {r['end_time_s']:.0f} | {r['samples']:,} | "
                  f"{r['bytes'] / 1e6:.2f} | {r['load_ms']:.0f} | {r['seek_ms_mean']:.1f} / {r['seek_ms_max']:.1f} |")
    md += ["", "| mission | speed | frames | fps | gap p50 / p99 / max (ms) | draw p50 / p95 / max (ms) |",
           "|---|---:|---:|---:|---:|---:|"]
    for r in results:
        for p in r["playback"]:
            md.append(f"| {r['mission']} | {p['speed']}x | {p['frames']} | {p['fps']:.1f} | "
                      f"{p['gap_p50_ms']:.1f} / {p['gap_p99_ms']:.1f} / {p['gap_max_ms']:.1f} | "
                      f"{p['draw_p50_ms']:.2f} / {p['draw_p95_ms']:.2f} / {p['draw_max_ms']:.2f} |")
    tmp = os.path.join(a.out, ".frame_rate.md.tmp")
    with open(tmp, "w") as f:
        f.write("\n".join(md) + "\n")
    os.replace(tmp, os.path.join(a.out, "frame_rate.md"))
    print(f"wrote {a.out}/frame_rate.md")


if __name__ == "__main__":
    main()
