#!/usr/bin/env python3
"""The README's picture of the 3D view: opens a report.html in headless Chromium (network off), puts the view at
time T with the manipulability ellipsoid shown, and writes a PNG of the view's canvas to OUT (OUT.tmp renamed).
Prints, as JSON, the console errors and the counts of the tip's (magenta) and the shown method's pixels.

Usage: report_screenshot.py REPORT.html T OUT.png
"""
import json
import os
import sys

from selenium.webdriver.common.by import By

import chromium_session
import report_interactive


def main(path, time_s, out_path):
    with chromium_session.opened(path, "1280,1000", offline=True,
                                 extra_arguments=["--enable-unsafe-swiftshader"]) as driver:
        element = driver.find_element(By.ID, "view3d")
        driver.execute_script("arguments[0].scrollIntoView(true);", element)
        driver.find_element(By.ID, "view3d-ellipsoid").click()
        driver.execute_script("window.holotrackReport.setTime(arguments[0]);", time_s)
        img = report_interactive.canvas_image(driver, element.find_element(By.TAG_NAME, "canvas"))
        colour = driver.execute_script("return window.holotrackReport.view.methods[0].color;")
        console = [e for e in driver.get_log("browser") if e.get("level") in ("SEVERE", "ERROR")]
    tmp = out_path + ".tmp"
    img.save(tmp, format="PNG", optimize=True)
    os.replace(tmp, out_path)
    json.dump({"console": console, "width": img.width, "height": img.height,
               "tip_pixels": report_interactive.count(img, "#ff00ff"),
               "method_pixels": report_interactive.count(img, colour)}, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], float(sys.argv[2]), sys.argv[3]))
