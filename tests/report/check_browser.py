"""`make browser-test`: the default study's report in a real browser, and its PDF.

Runs the default study (config/config.yaml, `make run`'s) end to end in a scratch
directory (its own results/ and run cache; the repository's results/ are left alone),
then opens results/default/report/report.html in headless Chromium and checks that
1. every figure (<img>) loads: complete, with a natural width > 0,
2. the page logs no console error and raises no script or resource error,
3. the findings are on screen: the Findings section is displayed, has a size, starts
   on the first screen and holds the first finding's text,
and that page 1 of report.pdf (pdftotext) carries the Findings heading and the first
finding. Saves a screenshot (report.png) beside the report. Installs the Debian packages
`chromium` and `poppler-utils` when missing (root, apt-get). Prints one line per check,
and last the number passed and failed; exit status 1 if any failed.

Chromium is driven without a DevTools client: a copy of the page gets a small script
that records the image states and any error into the DOM, which `--dump-dom` prints;
console messages of the unmodified page come from `--enable-logging=stderr`.

    python tests/report/check_browser.py [--report-dir results/default/report]
"""

from __future__ import annotations

import argparse
import html
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))
STUDY = "default"
PACKAGES = {"chromium": "chromium", "pdftotext": "poppler-utils"}
BROWSER_LIMIT_S = 120
STUDY_LIMIT_S = 1800
MARK = "corrugation-browser-check"
# Injected first in <head>: errors of any script or resource, console.error calls, and
# on load the state of every image and of the findings, written into the page.
PROBE = """<script>
(function () {
  var errors = [];
  window.addEventListener("error", function (e) {
    var t = e.target;
    errors.push(t && t !== window && t.tagName
      ? "resource " + t.tagName + " failed to load"
      : "script error: " + e.message);
  }, true);
  window.addEventListener("unhandledrejection", function (e) {
    errors.push("unhandled rejection: " + e.reason);
  });
  var consoleError = console.error;
  console.error = function () {
    errors.push("console.error: " + Array.prototype.join.call(arguments, " "));
    consoleError.apply(console, arguments);
  };
  window.addEventListener("load", function () {
    var images = Array.prototype.map.call(document.images, function (img) {
      return {alt: img.alt, complete: img.complete, width: img.naturalWidth,
              height: img.naturalHeight};
    });
    var section = document.getElementById("findings");
    var box = section ? section.getBoundingClientRect() : null;
    var style = section ? getComputedStyle(section) : null;
    var first = section ? section.querySelector("li") : null;
    var report = {
      images: images,
      errors: errors,
      findings: section ? {
        shown: style.display !== "none" && style.visibility !== "hidden",
        width: box.width, height: box.height, top: box.top + window.scrollY,
        viewport: window.innerHeight,
        text: section.innerText,
        first: first ? first.innerText : null
      } : null
    };
    var out = document.createElement("pre");
    out.id = "%(mark)s";
    out.textContent = JSON.stringify(report);
    document.body.appendChild(out);
  });
})();
</script>""".replace("%(mark)s", MARK)


def say(line: str) -> None:
    print(f"browser-test: {line}", flush=True)


def ensure_tools() -> dict[str, str]:
    """{tool: path}; installs the Debian packages of the missing ones (as root)."""
    missing = [tool for tool in PACKAGES if shutil.which(tool) is None]
    if missing:
        if os.geteuid() != 0 or shutil.which("apt-get") is None:
            raise SystemExit(
                f"browser-test: {', '.join(missing)} missing; install the Debian packages "
                f"{', '.join(PACKAGES[t] for t in missing)} (or run as root with apt-get)"
            )
        say(f"installing {', '.join(PACKAGES[t] for t in missing)} (apt-get)")
        env = os.environ | {"DEBIAN_FRONTEND": "noninteractive"}
        subprocess.run(["apt-get", "update", "-qq"], check=True, env=env)
        subprocess.run(["apt-get", "install", "-y", "-qq", *(PACKAGES[t] for t in missing)],
                       check=True, env=env, stdout=subprocess.DEVNULL)  # fmt: skip
    return {tool: shutil.which(tool) for tool in PACKAGES}


def build_default_report(root: Path) -> Path:
    """The default study end to end in `root` (links to the workflow, its own results)."""
    root.mkdir()
    for name in ("Snakefile", "workflow", "profiles", "config"):
        (root / name).symlink_to(REPO / name)
    start = time.perf_counter()
    proc = subprocess.run(
        [SNAKEMAKE, "--cores", "all"], cwd=root, stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT, text=True, timeout=STUDY_LIMIT_S,
    )  # fmt: skip
    if proc.returncode != 0:
        raise SystemExit(f"browser-test: the default study failed:\n{proc.stdout[-5000:]}")
    say(f"the default study, end to end: {time.perf_counter() - start:.0f} s")
    return root / "results" / STUDY / "report"


def chromium(browser: str, profile: Path, *args: str) -> subprocess.CompletedProcess:
    """Headless Chromium with a fresh profile and nothing that reaches the network."""
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
             "--no-first-run", "--disable-background-networking",
             "--disable-component-update", "--disable-sync", "--disable-dev-shm-usage",
             "--hide-scrollbars", f"--user-data-dir={profile}"]  # fmt: skip
    return subprocess.run([browser, *flags, *args], capture_output=True, text=True,
                          timeout=BROWSER_LIMIT_S)  # fmt: skip


def probed_copy(page: Path, where: Path) -> Path:
    """A copy of `page` with PROBE first in its <head> (the figures are embedded)."""
    text = page.read_text(encoding="utf-8")
    head = re.search(r"<head[^>]*>", text)
    if head is None:
        raise SystemExit(f"browser-test: {page} has no <head>")
    copy = where / "probed.html"
    copy.write_text(text[: head.end()] + PROBE + text[head.end() :], encoding="utf-8")
    return copy


def page_state(browser: str, page: Path, scratch: Path) -> dict:
    """What PROBE recorded once the page had loaded."""
    copy = probed_copy(page, scratch)
    proc = chromium(browser, scratch / "profile-dom", "--virtual-time-budget=15000",
                    "--window-size=1200,900", "--dump-dom", copy.as_uri())  # fmt: skip
    found = re.search(rf'<pre id="{MARK}">(.*?)</pre>', proc.stdout, re.S)
    if found is None:
        raise SystemExit(
            f"browser-test: the page never finished loading in Chromium (no {MARK} in "
            f"its DOM); chromium said:\n{proc.stderr[-3000:]}"
        )
    return json.loads(html.unescape(found.group(1)))


def console_lines(browser: str, page: Path, scratch: Path, screenshot: Path) -> list[str]:
    """The console messages of the unmodified page (with a screenshot of it)."""
    proc = chromium(browser, scratch / "profile-shot", "--enable-logging=stderr", "--v=0",
                    "--virtual-time-budget=15000", "--window-size=1200,2400",
                    f"--screenshot={screenshot}", page.as_uri())  # fmt: skip
    return [line for line in proc.stderr.splitlines() if "CONSOLE" in line]


def words(text: str) -> str:
    """Text with its whitespace and PDF line-break hyphens folded, for comparing."""
    return re.sub(r"\s+", " ", text.replace("-\n", "")).strip()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--report-dir", type=Path, help="check this report, build none")
    args = parser.parse_args()
    tools = ensure_tools()
    scratch = Path(tempfile.mkdtemp(prefix="browser-test-"))
    checks: list[tuple[str, bool, str]] = []
    try:
        report = args.report_dir or build_default_report(scratch / "study")
        page, pdf = report / "report.html", report / "report.pdf"
        state = page_state(tools["chromium"], page, scratch)
        images = state["images"]
        broken = [i["alt"] or "(no alt)" for i in images if not (i["complete"] and i["width"])]
        checks.append(("every figure loads", bool(images) and not broken,
                       f"{len(images)} images, {len(broken)} broken {broken[:3]}"))  # fmt: skip
        screenshot = report / "report.png"
        console = console_lines(tools["chromium"], page, scratch, screenshot)
        errors = state["errors"] + console
        checks.append(("no console or page errors", not errors, "; ".join(errors)[:500]))
        findings = state["findings"] or {}
        first = findings.get("first") or ""
        on_screen = (findings.get("shown") and findings.get("width", 0) > 0
                     and findings.get("height", 0) > 0
                     and findings.get("top", 1e9) < findings.get("viewport", 0)
                     and bool(first) and first in findings.get("text", ""))  # fmt: skip
        where = (
            f"{findings.get('width', 0):.0f}x{findings.get('height', 0):.0f} px at y = "
            f"{findings.get('top', 0):.0f} (first screen: {findings.get('viewport', 0)} px)"
        )
        checks.append(("the findings are on screen", bool(on_screen),
                       f"{where}; first: {first[:80]!r}"))  # fmt: skip
        checks.append(("a screenshot was taken", screenshot.is_file(), str(screenshot)))
        text = subprocess.run([tools["pdftotext"], "-f", "1", "-l", "1", str(pdf), "-"],
                              capture_output=True, text=True, check=True).stdout  # fmt: skip
        page_one = words(text)
        opening = words(first)[:60]
        checks.append(("page 1 of the PDF carries the findings",
                       "Findings" in page_one and bool(opening) and opening in page_one,
                       f"looked for 'Findings' and {opening!r}"))  # fmt: skip
    finally:
        shutil.rmtree(scratch / "profile-dom", ignore_errors=True)
        shutil.rmtree(scratch / "profile-shot", ignore_errors=True)
    for name, ok, detail in checks:
        say(f"{'ok  ' if ok else 'FAIL'} {name}: {detail}")
    failed = sum(not ok for _, ok, _ in checks)
    say(f"{len(checks) - failed} passed, {failed} failed (scratch: {scratch})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
