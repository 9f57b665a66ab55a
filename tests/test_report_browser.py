"""The report in a real browser: headless Chromium renders it as a reader would see it.

Chromium runs a small script on the loaded page that reports what the page is: the
tag of the first content, every image's natural size (0 for one that did not
load) and every element whose right edge passes the window (wide tables scroll
in their own box, which keeps the page itself inside it).  CI installs Chromium
and sets ``PAM_REQUIRE_BROWSER=1``: there a missing browser fails instead of
skipping; ``PAM_SCREENSHOT_DIR`` keeps a screenshot of each report.
"""

import json
import os
import pathlib
import re
import shutil
import subprocess

import numpy as np
import pytest

import pt_active_mount as pam

pytestmark = [pytest.mark.usefixtures("close_figures"),
              pytest.mark.filterwarnings("ignore::pt_active_mount.PlausibilityWarning")]

#: The width the report must fit, CSS px (a laptop's browser window).
WIDTH = 1280

_CHECK = """<script>
window.addEventListener("load", function () {
  var width = document.documentElement.clientWidth, wide = [];
  document.querySelectorAll("body *").forEach(function (e) {
    var box = e.getBoundingClientRect();
    if (box.right > width + 0.5 && !e.closest(".scroll"))
      wide.push(e.tagName + " right edge " + Math.round(box.right));
  });
  var first = document.body.firstElementChild, next = first && first.nextElementSibling;
  var result = {width: width, page_width: document.documentElement.scrollWidth,
                height: document.documentElement.scrollHeight, wide: wide,
                images: Array.from(document.images).map(function (i) {
                  return {alt: i.alt, complete: i.complete, width: i.naturalWidth}; }),
                first: first && first.tagName, second: next && next.tagName,
                second_id: next && next.id};
  var out = document.createElement("pre");
  out.id = "browser-check";
  out.textContent = JSON.stringify(result);
  document.body.appendChild(out);
});
</script>"""


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    if os.environ.get("PAM_REQUIRE_BROWSER") == "1":
        pytest.fail("PAM_REQUIRE_BROWSER=1 but no Chromium on PATH (apt install chromium)")
    pytest.skip("no headless Chromium here (CI installs Debian's chromium and runs this)")


def _run(browser, profile, *arguments):
    # the flags a closed network needs: no background connections, no sandbox as root
    command = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
               "--no-first-run", "--disable-background-networking", "--disable-sync",
               "--disable-component-update", f"--user-data-dir={profile}", *arguments]
    return subprocess.run(command, capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("name", ["park-singh-active", "transverse-rod"])
def test_the_report_reads_in_a_browser(name, tmp_path):
    browser = _chromium()
    path = pam.write_report(pam.example(name), tmp_path / "report")
    checked = tmp_path / "checked.html"
    checked.write_text(path.read_text().replace("</body>", _CHECK + "</body>"))
    run = _run(browser, tmp_path / "profile", f"--window-size={WIDTH},900",
               "--virtual-time-budget=10000", "--dump-dom", checked.as_uri())
    match = re.search(r'<pre id="browser-check">([^<]*)</pre>', run.stdout)
    assert match, f"Chromium gave no result (exit {run.returncode}): {run.stderr[-2000:]}"
    page = json.loads(match.group(1).replace("&quot;", '"').replace("&amp;", "&"))
    # the summary table is the first content, right under the title
    assert (page["first"], page["second"], page["second_id"]) == ("H1", "TABLE", "summary")
    # every figure loads (a data: URI the browser decodes), as many as the report drew
    figures = re.findall(r"!\[[^\]]*\]\(([^)]+\.png)\)", path.with_suffix(".md").read_text())
    assert len(page["images"]) == len(figures) >= 3
    for image in page["images"]:
        assert image["complete"] and image["width"] > 0, image
    # nothing passes the window's width: the page does not scroll sideways
    assert page["wide"] == [] and page["page_width"] <= page["width"], page
    folder = os.environ.get("PAM_SCREENSHOT_DIR")
    if folder:   # CI keeps what the reader sees, the whole page
        pathlib.Path(folder).mkdir(parents=True, exist_ok=True)
        shot = pathlib.Path(folder) / f"report-{name}.png"
        _run(browser, tmp_path / "profile", f"--window-size={WIDTH},{int(page['height'])}",
             "--hide-scrollbars", f"--screenshot={shot}", path.as_uri())
        assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_wide_table_scrolls_in_its_box_and_the_check_sees_an_overflow(tmp_path):
    """The check is a witness that can fail: a page wider than the window is caught."""
    browser = _chromium()
    wide = "<table><tr>" + "".join(f"<td>{'x' * 40}</td>" for _ in range(60)) + "</tr></table>"
    for boxed, caught in ((False, True), (True, False)):
        body = f'<div class="scroll" style="overflow-x:auto">{wide}</div>' if boxed else wide
        page = tmp_path / f"page{int(boxed)}.html"
        page.write_text(f"<!DOCTYPE html><html><body><h1>t</h1>{body}{_CHECK}</body></html>")
        run = _run(browser, tmp_path / "profile", f"--window-size={WIDTH},900",
                   "--virtual-time-budget=5000", "--dump-dom", page.as_uri())
        result = json.loads(re.search(r'<pre id="browser-check">([^<]*)</pre>', run.stdout)
                            .group(1).replace("&quot;", '"'))
        assert bool(result["wide"]) == caught and (result["page_width"] > WIDTH) == caught
        assert np.isfinite(result["height"])
