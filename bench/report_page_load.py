#!/usr/bin/env python3
"""How long a sweep page takes to open in headless Chromium, and to draw a clicked point's curves: the page of a
sweep with its logs kept (holotrack sweep --keep-logs) against the page of the same sweep without them, opened
alternately in one browser (the machine's speed drifts; the ratio is the figure). Not a test: it asserts nothing.

Usage (the system python, with Debian's chromium, chromium-driver and python3-selenium):
    /usr/bin/python3 bench/report_page_load.py KEPT_DIR PLAIN_DIR [--repeat 5]
prints, per page, the median over the repeats of the time from navigation to the load event and to the scatter
drawn, and for the kept page from a click on the middle point to its curves drawn (ms).
"""
import argparse
import os
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "report"))

import chromium_session  # noqa: E402

OPENED = """
const n = performance.getEntriesByType('navigation')[0];
return {load_ms: n.loadEventEnd - n.startTime, ready: !!window.holotrackReport.graphs['plot-sweep']};
"""

CLICK = """
const done = arguments[arguments.length - 1], start = performance.now();
window.holotrackLoadRun(arguments[0]);
(function wait() {
  const r = window.holotrackReport.sweepRun;
  if (r && r.state === 'loaded') { done(performance.now() - start); return; }
  if (r && r.state !== 'loading') { done(null); return; }
  setTimeout(wait, 1);
})();
"""


def main(argv):
    parser = argparse.ArgumentParser()
    parser.add_argument("kept")
    parser.add_argument("plain")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)
    pages = {"kept": os.path.join(args.kept, "report.html"), "plain": os.path.join(args.plain, "report.html")}
    times = {"kept": [], "plain": [], "click": []}
    with chromium_session.opened(pages["plain"], "1280,1000", offline=True) as driver:
        for _ in range(args.repeat):
            for name in ("plain", "kept"):
                driver.get("about:blank")
                driver.get("file://" + os.path.abspath(pages[name]))
                while driver.execute_script("return document.readyState") != "complete":
                    time.sleep(0.01)
                times[name].append(driver.execute_script(OPENED)["load_ms"])
                if name == "kept":
                    runs = driver.execute_script("return window.holotrackReport.graphs['plot-sweep'].numRows();")
                    times["click"].append(driver.execute_async_script(CLICK, runs // 2))
    for name, path in pages.items():
        print(f"{name}: {os.path.getsize(path)} bytes, opened in {statistics.median(times[name]):.0f} ms")
    print(f"kept/plain: {statistics.median(times['kept']) / statistics.median(times['plain']):.2f}")
    print(f"click to the curves drawn: {statistics.median(times['click']):.0f} ms (median of {args.repeat})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
