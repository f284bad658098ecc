#!/usr/bin/env python3
"""report/viewer.html in a real headless Chromium (issue 14, item 3; CTest label `browser`).

Runs a real small study (configs/quick.ini) and `mightysim report`, loads the page from file://
with --virtual-time-budget (virtual time: no sleeps, no timing dependence) and reads the DOM
(--dump-dom) and a screenshot (--screenshot). Every expected value comes from the trial files,
read here without the results reader: best_path.tsv's last point, the cells of its points by the
closed-square rule of docs/model.md (written here independently of the page), summary.json,
generations.csv and table1_best_fitness.csv. Python standard library only: the PNG is decoded
with zlib.

Usage: viewer_test.py BINARY SOURCE_DIR WORK_DIR
"""
import csv
import html.parser
import json
import math
import os
import shutil
import signal
import struct
import subprocess
import sys
import zlib

WINDOW = (1280, 1500)  # CSS pixels; the page fixes its figures' sizes in pixels
BUDGET_MS = 20000  # virtual time: the autoplay needs about 21 frames of 30 ms


def fail(message):
    print(f"viewer test: FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)


# ---- the trial files ---------------------------------------------------------------------------


def read_path(path):
    with open(path) as f:
        lines = f.read().splitlines()
    check(lines[0] == "x\ty\tphase", f"{path}: unexpected header {lines[0]!r}")
    points = []
    for line in lines[1:]:
        if line.strip():
            x, y, phase = line.split("\t")
            points.append((float(x), float(y), phase))
    return points


def covering_indices(v, cell, count):
    """Indices i in [0, count) whose closed interval [i * cell, (i + 1) * cell] contains v."""
    guess = int(math.floor(v / cell))
    return [i for i in range(guess - 1, guess + 2) if 0 <= i < count and i * cell <= v <= (i + 1) * cell]


def marked_cells(best_cells_tsv):
    """The distinct (column, row) cells of a best_cells.tsv (header step, phase, column, row)."""
    with open(best_cells_tsv) as f:
        rows = [line.rstrip("\n").split("\t") for line in f][1:]
    return len({(r[2], r[3]) for r in rows})


def distinct_cells(points, world):
    """The cells the coverage-phase points mark (docs/model.md, "Coverage"): every cell whose
    closed square contains the point, so a point on a grid line marks both sides."""
    columns = math.ceil(world["width"] / world["cell"])
    rows = math.ceil(world["height"] / world["cell"])
    cells = set()
    for x, y, phase in points:
        if phase != "coverage":
            continue
        for c in covering_indices(x, world["cell"], columns):
            for r in covering_indices(y, world["cell"], rows):
                cells.add((c, r))
    return len(cells)


def world_of(config):
    def rect(text):
        return [float(v) for v in text.split()]

    return {
        "width": float(config.get("world.width", "100")),
        "height": float(config.get("world.height", "100")),
        "cell": float(config.get("world.cell", "5")),
        "obstacles": [rect(p) for p in config.get("world.obstacle", "-1 30 40 40; 45 65 55 101").split(";") if p.strip()],
        "charger": rect(config.get("world.charger", "0 0 20 20")),
        "start": rect(config.get("world.start", "10 10 0")),
    }


# ---- Chromium ----------------------------------------------------------------------------------


class Browser:
    def __init__(self, work):
        self.work = work
        self.count = 0
        self.binary = shutil.which("chromium")
        check(self.binary, "chromium is not installed (scripts/install-deps.sh installs Debian's chromium)")

    def run(self, url, *, screenshot=None):
        """Loads url headless; returns the DOM (or writes the screenshot) and Chromium's log."""
        self.count += 1
        profile = os.path.join(self.work, f"chromium-profile-{self.count}")
        args = [
            self.binary, "--headless", "--no-sandbox", "--disable-gpu", f"--user-data-dir={profile}",
            "--no-first-run", "--no-default-browser-check", "--disable-extensions", "--disable-sync",
            "--disable-background-networking", "--disable-component-update", "--hide-scrollbars",
            "--force-device-scale-factor=1", "--force-color-profile=srgb",
            f"--window-size={WINDOW[0]},{WINDOW[1]}", f"--virtual-time-budget={BUDGET_MS}",
            "--enable-logging=stderr", "--v=0",
        ]
        args += [f"--screenshot={screenshot}"] if screenshot else ["--dump-dom"]
        args.append(url)
        # Its own process group, so that every process it started is stopped with it.
        process = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                   start_new_session=True, cwd=self.work)
        try:
            out, err = process.communicate(timeout=120)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.communicate()
            fail(f"chromium did not finish within 120 s on {url}")
        finally:
            try:
                os.killpg(process.pid, signal.SIGKILL)  # helpers it may have left behind
            except ProcessLookupError:
                pass
            shutil.rmtree(profile, ignore_errors=True)
        check(process.returncode == 0, f"chromium exited {process.returncode} on {url}: {err[-2000:]}")
        # Console messages of the page appear as CONSOLE lines in Chromium's log.
        for line in err.splitlines():
            check(not ("CONSOLE" in line and ("Uncaught" in line or ":ERROR:" in line)),
                  f"console error on {url}: {line}")
        if screenshot:
            check(os.path.exists(screenshot), f"no screenshot written for {url}")
        return out


class Dom(html.parser.HTMLParser):
    """The dumped DOM's elements: attributes by id, the children of a few lists, texts by id."""

    def __init__(self, text):
        super().__init__()
        self.by_id = {}
        self.tags = {}
        self.lists = {}  # id -> [(tag, attributes)] of the direct children (li, option)
        self.texts = {}
        self.root = {}  # the <html> element's attributes
        self.stack = []
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "html":
            self.root = a
        if tag in ("li", "option", "tr") and self.stack:
            for open_id in reversed([i for _, i in self.stack if i]):
                self.lists.setdefault(open_id, []).append((tag, a))
                break
        if "id" in a:
            self.by_id[a["id"]] = a
            self.tags[a["id"]] = tag
            self.texts[a["id"]] = ""
        if tag not in ("input", "br", "meta", "link", "img", "hr", "col", "area", "base", "wbr", "source"):
            self.stack.append((tag, a.get("id")))

    def handle_endtag(self, tag):
        while self.stack:
            t, _ = self.stack.pop()
            if t == tag:
                break

    def handle_data(self, data):
        for _, i in self.stack:
            if i:
                self.texts[i] += data


# ---- PNG ---------------------------------------------------------------------------------------


def read_png(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB or RGBA PNG."""
    with open(path, "rb") as f:
        data = f.read()
    check(data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    check(depth == 8 and colour in (2, 6) and interlace == 0, f"{path}: unsupported PNG {header}")
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous, pos = [], bytearray(stride), 0
    for _ in range(height):
        kind, line = raw[pos], bytearray(raw[pos + 1:pos + 1 + stride])
        pos += 1 + stride
        for i in range(stride):
            left = line[i - channels] if i >= channels else 0
            up = previous[i]
            corner = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 255
            elif kind == 2:
                line[i] = (line[i] + up) & 255
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                line[i] = (line[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 255
        rows.append([tuple(line[i:i + 3]) for i in range(0, stride, channels)])
        previous = line
    return width, height, rows


def hex_colour(text):
    text = text.lstrip("#")
    return tuple(int(text[i:i + 2], 16) for i in (0, 2, 4))


def close_to(a, b, tolerance=3):
    return all(abs(x - y) <= tolerance for x, y in zip(a, b))


def segment_distance(p, a, b):
    (px, py), (ax, ay), (bx, by) = p, a, b
    dx, dy = bx - ax, by - ay
    t = 0.0 if dx == dy == 0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy)))
    return math.hypot(px - ax - t * dx, py - ay - t * dy)


def clear_point(rect, world, path_points, avoid):
    """A point inside rect (clipped to the world) at least 1.5 units from its edges and from the
    grid lines, and more than 1.5 units from the path and from each point of avoid (the start
    pose's marker): there the page paints rect's own colour and nothing else."""
    x0, y0 = max(rect[0], 0.0), max(rect[1], 0.0)
    x1, y1 = min(rect[2], world["width"]), min(rect[3], world["height"])
    cell = world["cell"]
    segments = list(zip(path_points, path_points[1:]))
    y = y0 + 1.5
    while y <= y1 - 1.5:
        x = x0 + 1.5
        while x <= x1 - 1.5:
            on_grid = min(x % cell, cell - x % cell) < 1.5 or min(y % cell, cell - y % cell) < 1.5
            far = all(math.hypot(x - ax, y - ay) > 4 for ax, ay in avoid)
            if not on_grid and far and all(segment_distance((x, y), a, b) > 1.5 for a, b in segments):
                return x, y
            x += 0.5
        y += 0.5
    fail(f"no point of {rect} free of the path and the grid to check its colour")


# ---- the test ----------------------------------------------------------------------------------


def main():
    binary, source, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    results = os.path.join(work, "quick")
    for args in (["study", "--config", os.path.join(source, "configs", "quick.ini"), "--out", results, "--quiet",
                  "--no-report"], ["report", results]):
        r = subprocess.run([binary] + args, capture_output=True, text=True)
        check(r.returncode == 0, f"mightysim {' '.join(args)} exited {r.returncode}: {r.stderr}")
    page = os.path.join(results, "report", "viewer.html")
    check(os.path.exists(page), "mightysim report wrote no report/viewer.html")
    with open(page) as f:
        text = f.read()
    for remote in ("http://", "https://", "//cdn"):
        check(remote not in text.replace("http://www.w3.org/2000/svg", ""), f"viewer.html refers to {remote}")

    manifest = json.load(open(os.path.join(results, "manifest.json")))
    trials = {}  # (condition, run) -> (points, summary, cells of best_cells.tsv)
    for t in manifest["trials"]:
        d = os.path.join(results, "trials", t["condition"], f"run{t['run']}")
        trials[(t["condition"], t["run"])] = (read_path(os.path.join(d, "best_path.tsv")),
                                              json.load(open(os.path.join(d, "summary.json"))),
                                              marked_cells(os.path.join(d, "best_cells.tsv")))
    worlds = {c["name"]: world_of(c["config"]) for c in manifest["conditions"]}
    names = [c["name"] for c in manifest["conditions"]]

    def expect_final_state(state, condition, run, where):
        points, summary, marked = trials[(condition, run)]
        expected_cells = distinct_cells(points, worlds[condition])
        # The page shades the cells of best_cells.tsv (the simulator's); under the default
        # profile they are the path's cells by the test's own rule.
        check(int(state["data-cells"]) == marked,
              f"{where}: {state['data-cells']} cells covered, best_cells.tsv lists {marked}")
        check(state["data-step"] == state["data-steps"] == str(len(points)),
              f"{where}: step {state['data-step']} of {state['data-steps']}, the path has {len(points)} moves")
        check((float(state["data-x"]), float(state["data-y"])) == points[-1][:2],
              f"{where}: robot at ({state['data-x']}, {state['data-y']}), the path ends at {points[-1][:2]}")
        check(int(state["data-cells"]) == expected_cells,
              f"{where}: {state['data-cells']} cells covered, the path's points cover {expected_cells}")
        # The default profile: the page's rule is the simulator's, so summary.json agrees.
        check(expected_cells == summary["cells"], f"{where}: the path covers {expected_cells} cells, "
              f"summary.json counts {summary['cells']}")
        check(state["data-fitness-exact"] == "true", f"{where}: the fitness so far is not derived")
        check(float(state["data-fitness"]) == summary["fitness"],
              f"{where}: fitness so far {state['data-fitness']} at the end, summary.json {summary['fitness']}")

    browser = Browser(work)
    url = "file://" + os.path.abspath(page)

    # 1. The animation of the first condition's best run, played to its end at full speed.
    dom = Dom(browser.run(url + "#autoplay&speed=max&hover=10"))
    check("data-script-errors" not in dom.root, f"{dom.root.get('data-script-errors')} script error(s)")
    check(not dom.lists.get("errors"), f"script errors on the page: {dom.texts.get('errors')}")
    for control, tag in (("play", "button"), ("pause", "button"), ("step", "input"), ("condition", "select"),
                         ("run", "select"), ("world", "svg"), ("curves", "svg"), ("table1", "table")):
        check(dom.tags.get(control) == tag, f"no <{tag} id=\"{control}\"> on the page")
    check(dom.by_id["step"].get("type") == "range", "the step control is not a slider")
    state = dom.by_id["viewer-state"]
    check(state.get("data-ready") == "true", "the page's script did not finish starting")
    check(state["data-finished"] == "true" and state["data-playing"] == "false",
          f"the animation did not complete: finished={state['data-finished']} playing={state['data-playing']}")
    first = names[0]
    runs = sorted(run for (c, run) in trials if c == first)
    best = max(runs, key=lambda k: (trials[(first, k)][1]["fitness"], -k))  # lowest run on ties
    check(state["data-condition"] == first and state["data-run"] == str(best),
          f"shows {state['data-condition']} run {state['data-run']}, not {first}'s best run {best}")
    expect_final_state(state, first, best, "autoplay")
    check([a.get("value") for _, a in dom.lists.get("condition", [])] == [str(i) for i in range(len(names))],
          "the condition selector does not list every condition")
    check(len(dom.lists.get("run", [])) == len(runs), "the run selector does not list every run")
    # Figure 8's read-out at generation 10: each condition's mean gbest over its runs.
    readout = dom.texts["curve-readout"]
    for c in names:
        values = []
        for (cond, run) in trials:
            if cond == c:
                with open(os.path.join(results, "trials", c, f"run{run}", "generations.csv")) as f:
                    values.append(float(list(csv.DictReader(f))[10]["gbest_fitness"]))
        check(f"{c} {sum(values) / len(values):.3f}" in readout, f"read-out {readout!r} lacks {c}'s mean")
    # Table 1: report.md's numbers (table1_best_fitness.csv).
    with open(os.path.join(results, "report", "table1_best_fitness.csv")) as f:
        table1 = list(csv.DictReader(f))
    table_text = dom.texts["table1"]
    for row in table1:
        check(row["condition"] in table_text and row["best_run"] in table_text, "Table 1 lacks a condition")
        check(f"{float(row['best_fitness']):g}" in table_text or f"{float(row['best_fitness']):.3f}" in table_text,
              f"Table 1 lacks {row['condition']}'s best fitness {row['best_fitness']}")

    # 2. Every run of every condition, replayed to its end by the page (#sweep).
    dom = Dom(browser.run(url + "#sweep"))
    check(dom.by_id["viewer-state"].get("data-sweep") == "done", "the sweep did not finish")
    items = [a for tag, a in dom.lists.get("sweep", []) if tag == "li"]
    check(len(items) == len(trials), f"the page embeds {len(items)} runs, the study has {len(trials)}")
    for a in items:
        expect_final_state(a, a["data-condition"], int(a["data-run"]), f"{a['data-condition']} run {a['data-run']}")

    # 3. Screenshots at step 0 and at the end: the palette at the charger and an obstacle, the robot.
    for hash_, stage in (("#step=0", "start"), ("#step=end", "end")):
        dom = Dom(browser.run(url + hash_))
        state = dom.by_id["viewer-state"]
        shot = os.path.join(work, f"viewer-{stage}.png")
        browser.run(url + hash_, screenshot=shot)
        width, height, pixels = read_png(shot)
        check((width, height) == WINDOW, f"screenshot is {width}x{height}")
        left, top = float(state["data-origin-left"]), float(state["data-origin-top"])
        scale = float(state["data-px-per-unit"])

        def pixel(x, y):
            return pixels[int(round(top - y * scale))][int(round(left + x * scale))]

        condition, run = state["data-condition"], int(state["data-run"])
        world = worlds[condition]
        points = trials[(condition, run)][0]
        path = [tuple(world["start"][:2])] + [p[:2] for p in points]
        avoid = [tuple(world["start"][:2]), points[-1][:2]]
        if stage == "start":  # no cell covered yet: each region shows its plain colour
            for what, rect in (("charger", world["charger"]), ("obstacle", world["obstacles"][0])):
                x, y = clear_point(rect, world, path, avoid)
                expected, got = hex_colour(state[f"data-palette-{what}"]), pixel(x, y)
                check(close_to(got, expected), f"pixel {got} at the {what} ({x}, {y}), palette {expected}")
        else:  # the robot at the path's end, and the path drawn
            robot = pixel(*points[-1][:2])
            check(close_to(robot, hex_colour(state["data-palette-robot"])),
                  f"pixel {robot} at the robot's position, palette {state['data-palette-robot']}")
            coverage = hex_colour(state["data-palette-coverage"])
            drawn = sum(close_to(p, coverage, 40) for row in pixels for p in row)
            check(drawn > 100, f"only {drawn} pixels of the path's colour at the end")
    check(hex_colour(state["data-palette-charger"]) != hex_colour(state["data-palette-obstacle"]),
          "charger and obstacle share a colour")
    print(f"viewer test: passed ({len(trials)} runs, {browser.count} Chromium loads)")


if __name__ == "__main__":
    main()
