"""Opens a mission replay (replay.html) in headless chromium and checks what it draws.

    test_replay.py --cti build/experiments/cti --scenario experiments/scenarios/magicc_lab.yaml \
                   --artifacts build/tests/artifacts

Flies the scenario with `cti simulate --out`, loads the page from the file system, and fails on
any console message of level warning or above. It seeks to three times (before the first pop-up
is detected, just after, and late in the flight) and at each checks, against trajectory.csv and
events.csv from the same run:
  - the position each vehicle is drawn at: in the screenshot, the pixel where trajectory.csv puts
    the vehicle has the vehicle's colour (its marker is drawn on top of everything), within
    `--pixel-tolerance` pixels; and the vehicle table in the page gives the same position;
  - the pop-ups shown: the count the page gives equals the threats detected by then in
    events.csv, each detected pop-up is drawn at its position in the screenshot, and none that is
    still undetected is.
At the end it checks that every hit summary.json counts is marked on the lethal circle of a
threat the vehicle is scored as hitting. Then it zooms with the wheel and fits with a double click, plays for a second and checks that
time moved, opens the page at #t=100, and opens a copy whose data is in another format, which
must say so on the page and in the console. Screenshots go to --artifacts.
Exit 0: passed; 1: a check failed; 77: no chromium (skipped), unless CTI_REQUIRE_BROWSER=1.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import webdriver  # noqa: E402

SKIP = 77
failures = []


def check(ok, message):
    if not ok:
        failures.append(message)
        print("FAIL: " + message)
    return ok


def hex_rgb(c):
    return tuple(int(c[i:i + 2], 16) for i in (1, 3, 5))


def near(a, b, tol=12):
    return all(abs(x - y) <= tol for x, y in zip(a, b))


def load_flight(out_dir):
    with open(os.path.join(out_dir, "trajectory.csv"), newline="") as f:
        samples = list(csv.DictReader(f))
    with open(os.path.join(out_dir, "events.csv"), newline="") as f:
        events = list(csv.DictReader(f))
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    return samples, events, summary


def pick_times(samples, events, summary):
    """Three sample times of the flight: before the first detection, just after it, late."""
    ids = [v["id"] for v in summary["vehicles"]]
    by_time = {}
    for s in samples:
        by_time.setdefault(s["time"], {})[s["vehicle"]] = s
    common = sorted((float(t), t) for t, row in by_time.items() if len(row) == len(ids))
    detections = sorted(float(e["time"]) for e in events if e["type"] == "detection")
    last = common[-1][0]

    def at_or_after(t):
        return next((c for c in common if c[0] >= t), common[-1])
    picks = []
    if detections:
        picks.append(at_or_after(0.5 * detections[0]))
        picks.append(at_or_after(detections[0] + 1e-9))
    picks.append(at_or_after(0.85 * last))
    picks.append(at_or_after(0.3 * last))
    out = []
    for p in picks:
        if p not in out:
            out.append(p)
    return sorted(out[:3]), by_time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cti", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--artifacts", required=True)
    ap.add_argument("--pixel-tolerance", type=int, default=2)
    ap.add_argument("--simulate-args", default="", help="more `cti simulate` options, one string")
    a = ap.parse_args()
    if not webdriver.find_browser():
        msg = "chromium and chromedriver are not installed (scripts/setup.sh installs them)"
        if os.environ.get("CTI_REQUIRE_BROWSER") == "1":
            print("FAIL: " + msg)
            return 1
        print("skipped: " + msg)
        return SKIP
    os.makedirs(a.artifacts, exist_ok=True)
    stem = os.path.splitext(os.path.basename(a.scenario))[0]

    with tempfile.TemporaryDirectory(prefix="cti-replay-") as out:
        subprocess.run([a.cti, "simulate", a.scenario, "--out", out, *a.simulate_args.split()], check=True,
                       stdout=subprocess.DEVNULL)
        if a.simulate_args:
            stem += "_" + "_".join(x.strip("-") for x in a.simulate_args.split())
        samples, events, summary = load_flight(out)
        page = os.path.join(out, "replay.html")
        with open(page, encoding="utf-8") as f:
            html = f.read()
        check("http://" not in html and "https://" not in html, "the page refers to the network")

        threats = {t["id"]: t for t in summary["threats"]}
        detected_at = {}
        for e in events:
            if e["type"] == "detection":
                for tid in e["threat"].split(";"):
                    detected_at.setdefault(tid, float(e["time"]))
        popups = [t for t in summary["threats"] if t["detection"] != "known"]
        colours = {v["id"]: None for v in summary["vehicles"]}

        with webdriver.Browser() as b:
            b.open(page)
            b.wait_for("window.ctiReplay && window.ctiReplay.ready")
            for entry in b.console():
                check(entry["level"] not in ("SEVERE", "WARNING"), f"console on load: {entry['message']}")
            stored = b.run("return window.ctiReplay.samples();")
            check(stored == len(samples), f"the page holds {stored} samples, trajectory.csv {len(samples)}")
            rect = b.run("const r = document.getElementById('layer-top').getBoundingClientRect();"
                         "return [r.left, r.top, window.devicePixelRatio];")
            times, by_time = pick_times(samples, events, summary)
            for n, (t, key) in enumerate(times):
                b.run("window.ctiReplay.seek(arguments[0]);", t)
                state = b.run("return window.ctiReplay.state();")
                table = b.run("return Array.from(document.querySelectorAll('#vehicles tbody tr'))"
                              ".map(r => [r.dataset.vehicle, Number(r.dataset.x), Number(r.dataset.y)]);")
                shown_text = b.run("return document.getElementById('popups-shown').textContent;")
                png = b.screenshot()
                shot = os.path.join(a.artifacts, f"replay_{stem}_{n + 1}_t{t:.2f}.png")
                with open(shot, "wb") as f:
                    f.write(png)
                width, height, img = webdriver.read_png(png)
                print(f"t = {t:.2f} s: screenshot {shot}")

                def screen(x, y):
                    cx, cy = b.run("return window.ctiReplay.canvasPixel(arguments[0], arguments[1]);", x, y)
                    return rect[0] + cx / rect[2], rect[1] + cy / rect[2]

                def colour_near(sx, sy, rgb, tol):
                    ix, iy = round(sx), round(sy)
                    for dy in range(-tol, tol + 1):
                        for dx in range(-tol, tol + 1):
                            X, Y = ix + dx, iy + dy
                            if 0 <= X < width and 0 <= Y < height and near(img[Y][X], rgb):
                                return True
                    return False

                diag = ((summary["field"]["x_max"] - summary["field"]["x_min"]) ** 2 +
                        (summary["field"]["y_max"] - summary["field"]["y_min"]) ** 2) ** 0.5
                rows = by_time[key]
                screens = {}
                for v in state["vehicles"]:
                    s = rows[v["id"]]
                    x, y = float(s["x"]), float(s["y"])
                    colours[v["id"]] = v["color"]
                    check(abs(v["x"] - x) <= 1e-5 * diag and abs(v["y"] - y) <= 1e-5 * diag,
                          f"t = {t}: vehicle {v['id']} at ({v['x']}, {v['y']}) in the page, ({x}, {y}) in trajectory.csv")
                    screens[v["id"]] = screen(x, y)
                for vid, tx, ty in table:
                    s = rows[vid]
                    check(abs(tx - float(s["x"])) <= 1e-5 * diag and abs(ty - float(s["y"])) <= 1e-5 * diag,
                          f"t = {t}: vehicle table gives {vid} at ({tx}, {ty}), trajectory.csv ({s['x']}, {s['y']})")
                for vid, (sx, sy) in screens.items():
                    crowded = any(o != vid and abs(sx - ox) + abs(sy - oy) < 12 for o, (ox, oy) in screens.items())
                    if crowded:
                        print(f"  vehicle {vid}: another marker within 12 px, colour not checked")
                        continue
                    check(colour_near(sx, sy, hex_rgb(colours[vid]), a.pixel_tolerance),
                          f"t = {t}: vehicle {vid} is not drawn at pixel ({sx:.1f}, {sy:.1f}) "
                          f"(colour {colours[vid]}, found {img[round(sy)][round(sx)]})")
                expected = sorted(tid for tid, td in detected_at.items() if td <= t + 1e-9 and tid in threats
                                  and threats[tid]["detection"] != "known")
                check(sorted(state["popups_shown"]) == expected,
                      f"t = {t}: page shows pop-ups {state['popups_shown']}, events.csv has {expected} detected")
                check(shown_text == str(len(expected)), f"t = {t}: panel says {shown_text} pop-ups, expected {len(expected)}")
                popup_colour = hex_rgb(b.run("return window.ctiReplay.palette.popup_edge;"))
                for p in popups:
                    sx, sy = screen(p["position"][0], p["position"][1])
                    if any(abs(sx - ox) + abs(sy - oy) < 14 for ox, oy in screens.values()):
                        continue  # under a vehicle marker
                    drawn = colour_near(sx, sy, popup_colour, 1)
                    check(drawn == (p["id"] in expected),
                          f"t = {t}: pop-up {p['id']} {'not ' if not drawn else ''}drawn at ({sx:.1f}, {sy:.1f})"
                          f" but {'detected' if p['id'] in expected else 'not detected yet'}")
                print(f"  vehicles at {', '.join(f'{k} ({x:.0f}, {y:.0f}) px' for k, (x, y) in screens.items())};"
                      f" pop-ups shown {len(expected)} of {len(popups)}")
            # At the end every hit summary.json counts is marked: a red cross on the lethal circle
            # of a threat the vehicle is scored as hitting.
            b.run("window.ctiReplay.seek(window.ctiReplay.endTime);")
            state = b.run("return window.ctiReplay.state();")
            img_w, img_h, img = webdriver.read_png(b.screenshot())
            check(len(state["hits"]) == summary["hits"],
                  f"the page marks {len(state['hits'])} hits, summary.json counts {summary['hits']}")
            hit_threats = {v["id"]: list(v["hit_threats"]) for v in summary["vehicles"]}
            ends = {v["id"]: b.run("return window.ctiReplay.canvasPixel(arguments[0], arguments[1]);", v["x"], v["y"])
                    for v in state["vehicles"]}
            for h in state["hits"]:
                th = threats[h["threat"]]
                check(h["threat"] in hit_threats[h["vehicle"]],
                      f"hit of {h['vehicle']} on {h['threat']}, which summary.json does not score")
                dist = ((h["x"] - th["position"][0]) ** 2 + (h["y"] - th["position"][1]) ** 2) ** 0.5
                check(abs(dist - th["lethal_radius"]) <= 1e-6 * th["lethal_radius"],
                      f"hit of {h['vehicle']} on {h['threat']} marked {dist} m from it, lethal radius {th['lethal_radius']} m")
                cx, cy = b.run("return window.ctiReplay.canvasPixel(arguments[0], arguments[1]);", h["x"], h["y"])
                sx, sy = rect[0] + cx / rect[2], rect[1] + cy / rect[2]
                if any(abs(cx - ex) + abs(cy - ey) < 14 for ex, ey in ends.values()):
                    continue
                hit_colour = hex_rgb(b.run("return window.ctiReplay.palette.hit;"))
                red = any(near(img[round(sy) + dy][round(sx) + dx], hit_colour, 30)
                          for dy in range(-2, 3) for dx in range(-2, 3)
                          if 0 <= round(sy) + dy < img_h and 0 <= round(sx) + dx < img_w)
                check(red, f"hit of {h['vehicle']} on {h['threat']} not drawn at ({sx:.1f}, {sy:.1f}) px")
            if state["hits"]:
                with open(os.path.join(a.artifacts, f"replay_{stem}_end.png"), "wb") as f:
                    f.write(b.screenshot())
                print(f"  {len(state['hits'])} hits marked at the end")

            # Zoom in about the map's centre with the wheel, then fit again with a double click.
            before = b.run("return window.ctiReplay.canvasPixel(arguments[0], arguments[1]);", 0.0, 0.0)
            b.run("const m = document.getElementById('map'), r = m.getBoundingClientRect();"
                  "m.dispatchEvent(new WheelEvent('wheel', {deltaY: -400, clientX: r.left + r.width / 2,"
                  " clientY: r.top + r.height / 2, bubbles: true, cancelable: true}));")
            b.run_async("const done = arguments[arguments.length - 1]; requestAnimationFrame(() => requestAnimationFrame(() => done()));")
            zoomed = b.run("return window.ctiReplay.canvasPixel(arguments[0], arguments[1]);", 0.0, 0.0)
            check(abs(zoomed[0] - before[0]) > 10, f"the wheel did not zoom (origin at {before} px, then {zoomed} px)")
            b.run("document.getElementById('map').dispatchEvent(new MouseEvent('dblclick', {bubbles: true}));")
            fitted = b.run("return window.ctiReplay.canvasPixel(arguments[0], arguments[1]);", 0.0, 0.0)
            check(max(abs(fitted[0] - before[0]), abs(fitted[1] - before[1])) < 1e-6,
                  f"a double click did not fit the field again ({before} px before, {fitted} px after)")
            b.run("window.ctiReplay.seek(0); window.ctiReplay.setSpeed(1); window.ctiReplay.play();")
            t_played = b.run_async("const done = arguments[arguments.length - 1]; setTimeout(() => { window.ctiReplay.pause();"
                                   " done(window.ctiReplay.time()); }, 1000);")
            check(t_played > 0.5, f"played 1 s at 1x, the clock reads {t_played} s")
            # A pause and a play within one frame must not leave two frame loops running.
            b.run("window.ctiReplay.seek(0); window.ctiReplay.setSpeed(1); window.ctiReplay.play();")
            b.run_async("const done = arguments[arguments.length - 1]; requestAnimationFrame(() => {"
                        " window.ctiReplay.pause(); window.ctiReplay.resetStats(); window.ctiReplay.play();"
                        " setTimeout(() => done(), 0); });")
            t_twice = b.run_async("const done = arguments[arguments.length - 1]; setTimeout(() => {"
                                  " window.ctiReplay.pause(); done(window.ctiReplay.time()); }, 1000);")
            frames = b.run("return window.ctiReplay.stats().frameAt.length;")
            check(t_twice < 1.5 and frames < 70,
                  f"after a pause and a play in one frame, 1 s at 1x reads {t_twice} s with {frames} frames")
            for entry in b.console():
                check(entry["level"] not in ("SEVERE", "WARNING"), f"console: {entry['message']}")

            # A link with #t= opens at that time.
            b.open("file://" + os.path.abspath(page) + "#t=100")
            b.wait_for("window.ctiReplay && window.ctiReplay.ready")
            opened = b.run("return window.ctiReplay.time();")
            check(abs(opened - 100) < 1e-9, f"#t=100 opened the replay at t = {opened} s")

            # Data the page cannot read is said on the page, not drawn.
            broken = os.path.join(out, "broken.html")
            with open(broken, "w", encoding="utf-8") as f:
                f.write(html.replace('"format":"cti-replay-1"', '"format":"cti-replay-0"', 1))
            b.console()
            b.open(broken)
            shown = b.run("const e = document.getElementById('error'); return e.hidden ? '' : e.textContent;")
            check("cti-replay-0" in shown, f"a replay in another format shows no error (error box: {shown!r})")
            check(any(e["level"] == "SEVERE" for e in b.console()), "a replay in another format logs no error")
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("replay checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
