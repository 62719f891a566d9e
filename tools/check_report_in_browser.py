#!/usr/bin/python3
"""Open a report page in headless Chromium and check that it renders.

    /usr/bin/python3 tools/check_report_in_browser.py REPORT.html SCREENSHOT.png

Starts Debian's chromedriver (/usr/bin/chromedriver, package chromium-driver) on a free local
port and talks the W3C WebDriver protocol to it (standard library only). Checks that the page
has tables and every one renders with rows, that every <img> has loaded and decoded (complete,
natural width and height > 0) and that the browser console has no error (SEVERE entries);
writes a full-page PNG screenshot. Prints one JSON line:
  {"tables", "tables_total", "images", "images_decoded", "console_errors", "screenshot"}
Exit status 0 if every check passes, 1 with one line on stderr naming the failed check, 2 on
bad usage, a missing Chromium or chromedriver, or when the browser cannot be driven. The
session and chromedriver are always shut down; the whole check is bounded (DEADLINE_S).
"""
import base64
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from pathlib import Path

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
# The check up to the cleanup [s] (the cleanup takes at most 15 s more); one request at
# most REQUEST_S.
DEADLINE_S = 40
REQUEST_S = 30
WINDOW_WIDTH = 1280
# Chromium refuses larger windows; a longer page is shot down to this height [px].
MAX_WINDOW_HEIGHT = 16000

# What the page shows, read inside the browser.
PAGE_STATE = """
const tables = Array.from(document.querySelectorAll('table'));
const images = Array.from(document.images);
const decoded = i => i.complete && i.naturalWidth > 0 && i.naturalHeight > 0;
return {
  ready: document.readyState,
  tables_total: tables.length,
  tables: tables.filter(t => t.rows.length > 0 && t.getBoundingClientRect().height > 0).length,
  images: images.length,
  images_complete: images.filter(i => i.complete).length,
  images_decoded: images.filter(decoded).length,
  broken_images: images.filter(i => !decoded(i)).map(i => i.alt || i.src.slice(0, 40)),
  height: Math.max(document.body ? document.body.scrollHeight : 0,
                   document.documentElement.scrollHeight),
  chrome_height: window.outerHeight - window.innerHeight
};
"""


class Unusable(Exception):
    """The browser could not be started or driven (exit status 2)."""


def stop(message, status):
    print(f"check_report_in_browser: {'error: ' if status == 2 else ''}{message}", file=sys.stderr)
    sys.exit(status)


def on_deadline(signum, frame):
    raise Unusable(f"the check did not finish within {DEADLINE_S} s")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class WebDriver:
    """The few W3C WebDriver commands the check needs, over HTTP/JSON."""

    def __init__(self, port):
        self.base = f"http://127.0.0.1:{port}"
        self.session = None

    def call(self, method, path, body=None, timeout=REQUEST_S):
        data = None if body is None else json.dumps(body).encode()
        request = urllib.request.Request(self.base + path, data=data, method=method,
                                         headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(request, timeout=timeout) as response:
                return json.loads(response.read())["value"]
        except urllib.error.HTTPError as error:
            try:
                value = json.loads(error.read())["value"]
                detail = f"{value.get('error')}: {value.get('message', '').splitlines()[0]}"
            except (ValueError, KeyError, AttributeError, IndexError):
                detail = str(error)
            raise Unusable(f"{method} {path}: {detail}") from None
        except (OSError, ValueError, KeyError) as error:
            raise Unusable(f"{method} {path}: {error}") from None

    def wait_ready(self, seconds):
        until = time.monotonic() + seconds
        while time.monotonic() < until:
            try:
                if self.call("GET", "/status", timeout=2).get("ready"):
                    return
            except Unusable:
                pass
            time.sleep(0.1)
        raise Unusable(f"chromedriver did not start within {seconds} s")

    def start(self, profile):
        options = {"binary": CHROMIUM,
                   "args": ["--headless=new", "--no-sandbox", "--disable-gpu",
                            f"--window-size={WINDOW_WIDTH},800", f"--user-data-dir={profile}",
                            "--hide-scrollbars"]}
        capabilities = {"browserName": "chrome", "goog:chromeOptions": options,
                        "goog:loggingPrefs": {"browser": "ALL"},
                        "timeouts": {"pageLoad": REQUEST_S * 1000, "script": 10000}}
        value = self.call("POST", "/session", {"capabilities": {"alwaysMatch": capabilities}})
        self.session = value["sessionId"]

    def command(self, method, name, body=None):
        return self.call(method, f"/session/{self.session}/{name}", body)

    def script(self, source):
        return self.command("POST", "execute/sync", {"script": source, "args": []})

    def browser_log(self):
        # chromedriver's own endpoint; older versions only have the legacy /log.
        try:
            return self.command("POST", "se/log", {"type": "browser"})
        except Unusable:
            return self.command("POST", "log", {"type": "browser"})

    def quit(self):
        if self.session is not None:
            try:
                self.call("DELETE", f"/session/{self.session}", timeout=5)
            except Unusable:
                pass
            self.session = None


def load(driver, page):
    """Navigate to the page and wait (up to 10 s) until the document and every image are
    complete (a broken image is complete too, with no natural size)."""
    driver.command("POST", "url", {"url": page.as_uri()})
    state = driver.script(PAGE_STATE)
    until = time.monotonic() + 10
    while (state["ready"] != "complete" or state["images_complete"] < state["images"]) and \
            time.monotonic() < until:
        time.sleep(0.2)
        state = driver.script(PAGE_STATE)
    return state


def full_page_screenshot(driver, state, path):
    """The window grown to the document's height, then one screenshot."""
    height = min(state["height"] + state["chrome_height"], MAX_WINDOW_HEIGHT)
    driver.command("POST", "window/rect", {"width": WINDOW_WIDTH, "height": height})
    png = base64.b64decode(driver.command("GET", "screenshot"))
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name("." + path.name + ".tmp")
    tmp.write_bytes(png)
    os.replace(tmp, path)


def failed_check(state):
    """One line naming the first failed check, or None."""
    if state["tables_total"] == 0:
        return "the page has no table"
    if state["tables"] < state["tables_total"]:
        return (f"{state['tables_total'] - state['tables']} of {state['tables_total']} tables are "
                "empty or not rendered")
    if state["images_decoded"] < state["images"]:
        return (f"{state['images'] - state['images_decoded']} of {state['images']} images did not "
                f"load or decode: {'; '.join(state['broken_images'])}")
    if state["console_errors"]:
        return f"{len(state['console_errors'])} console errors, first: {state['console_errors'][0]}"
    return None


def check(page, screenshot, profile):
    port = free_port()
    # Its own process group, so that chromedriver and the browser it starts can be ended together.
    server = subprocess.Popen([CHROMEDRIVER, f"--port={port}"], stdin=subprocess.DEVNULL,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    driver = WebDriver(port)
    try:
        driver.wait_ready(10)
        driver.start(profile)
        state = load(driver, page)
        state["console_errors"] = [e.get("message", "") for e in driver.browser_log()
                                   if e.get("level") == "SEVERE"]
        full_page_screenshot(driver, state, screenshot)
        state["screenshot"] = str(screenshot)
        return state
    finally:
        # No deadline inside the cleanup: it has its own timeouts.
        signal.alarm(0)
        driver.quit()
        end_process_group(server)


def end_process_group(server):
    for sig, wait in ((signal.SIGTERM, 5), (signal.SIGKILL, 5)):
        try:
            os.killpg(server.pid, sig)
        except ProcessLookupError:
            return
        try:
            server.wait(wait)
            return
        except subprocess.TimeoutExpired:
            continue


def main(argv):
    if len(argv) != 2:
        stop("usage: check_report_in_browser.py REPORT.html SCREENSHOT.png", 2)
    page, screenshot = Path(argv[0]).resolve(), Path(argv[1]).resolve()
    if not page.is_file():
        stop(f"no report page {page}", 2)
    for program, package in ((CHROMIUM, "chromium"), (CHROMEDRIVER, "chromium-driver")):
        if not os.access(program, os.X_OK):
            stop(f"{program} is missing: install Debian's {package} (scripts/setup does)", 2)
    signal.signal(signal.SIGALRM, on_deadline)
    signal.alarm(DEADLINE_S)
    profile = tempfile.mkdtemp(prefix="check_report_profile_")
    try:
        state = check(page, screenshot, profile)
    except Unusable as error:
        stop(str(error), 2)
    finally:
        signal.alarm(0)
        shutil.rmtree(profile, ignore_errors=True)
    print(json.dumps({k: state[k] for k in ("tables", "tables_total", "images", "images_decoded",
                                            "console_errors", "screenshot")}))
    reason = failed_check(state)
    if reason:
        stop(reason, 1)


if __name__ == "__main__":
    main(sys.argv[1:])
