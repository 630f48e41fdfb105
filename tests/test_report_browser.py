"""report.html in a real headless Chromium: every image loads, the audio plays, no console errors.

Drives Debian's /usr/bin/chromium through /usr/bin/chromedriver over the W3C WebDriver protocol
(plain HTTP on 127.0.0.1, standard library only; nothing is downloaded). `make browser-deps`
installs both; without them the test is skipped, except under CI, where it fails.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from eulerdisk import cli

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")

if not (CHROMIUM.exists() and CHROMEDRIVER.exists()):
    if os.environ.get("CI"):
        pytest.fail("chromium/chromedriver missing under CI: `make browser-deps` should have installed them",
                    pytrace=False)
    pytest.skip("needs Debian's chromium and chromium-driver (make browser-deps)", allow_module_level=True)


class WebDriver:
    """The few W3C WebDriver commands the test needs."""

    def __init__(self):
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        self.port = s.getsockname()[1]
        s.close()
        self.proc = subprocess.Popen([str(CHROMEDRIVER), f"--port={self.port}"], stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + 20
        while True:
            try:
                self._call("GET", "/status", timeout=1)
                break
            except (urllib.error.URLError, ConnectionError, OSError):
                if time.monotonic() > deadline or self.proc.poll() is not None:
                    self.proc.kill()
                    raise RuntimeError("chromedriver did not start") from None
                time.sleep(0.1)
        caps = {"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": str(CHROMIUM), "args": [
                "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--autoplay-policy=no-user-gesture-required", "--allow-file-access-from-files"]},
            "goog:loggingPrefs": {"browser": "ALL"},
        }}}
        self.sid = self._call("POST", "/session", caps, timeout=60)["sessionId"]
        self._call("POST", f"/session/{self.sid}/timeouts", {"script": 30000, "pageLoad": 60000})

    def _call(self, method: str, path: str, body=None, timeout: float = 90):
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(f"http://127.0.0.1:{self.port}{path}", data=data, method=method,
                                     headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=timeout) as r:
                return json.loads(r.read())["value"]
        except urllib.error.HTTPError as e:
            raise AssertionError(f"WebDriver {method} {path}: {e.read().decode()[:500]}") from None

    def get(self, url: str) -> None:
        self._call("POST", f"/session/{self.sid}/url", {"url": url})

    def js(self, script: str):
        return self._call("POST", f"/session/{self.sid}/execute/sync", {"script": script, "args": []})

    def js_async(self, script: str):
        return self._call("POST", f"/session/{self.sid}/execute/async", {"script": script, "args": []})

    def console(self) -> list[dict]:
        return self._call("POST", f"/session/{self.sid}/se/log", {"type": "browser"})

    def quit(self) -> None:
        try:
            self._call("DELETE", f"/session/{self.sid}", timeout=20)
        finally:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()


IMAGES = """return Array.from(document.images).map(i => ({alt: i.alt, complete: i.complete,
    width: i.naturalWidth, height: i.naturalHeight}));"""

# wait until the audio can play through, play it to its end, report its state
AUDIO = """const done = arguments[arguments.length - 1];
const a = document.querySelector('audio');
if (!a) { done({missing: true}); return; }
const report = (how) => done({how: how, readyState: a.readyState, duration: a.duration,
    error: a.error ? a.error.code : null, ended: a.ended, currentTime: a.currentTime,
    canPlay: a.canPlayType('audio/wav')});
const play = () => { a.addEventListener('ended', () => report('played'), {once: true});
                     a.play().catch(e => report('play failed: ' + e)); };
a.addEventListener('error', () => report('error'));
if (a.readyState >= 4) { play(); } else { a.addEventListener('canplaythrough', play, {once: true}); a.load(); }
setTimeout(() => report('timeout'), 20000);"""


def _check(driver: WebDriver, url: str) -> tuple[list[dict], dict, list[dict]]:
    driver.get(url)
    driver.js_async("const d = arguments[arguments.length - 1]; if (document.readyState === 'complete') d(1); "
                    "else window.addEventListener('load', () => d(1));")
    return driver.js(IMAGES), driver.js_async(AUDIO), [e for e in driver.console() if e["level"] == "SEVERE"]


@pytest.fixture(scope="module")
def driver():
    d = WebDriver()
    yield d
    d.quit()


def test_report_in_headless_chromium(tmp_path, driver):
    out = tmp_path / "rep"
    assert cli.main(["reproduce", "--quick", "--out", str(out), "--quiet"]) == 0
    images, audio, errors = _check(driver, (out / "report.html").resolve().as_uri())
    assert len(images) >= 9 + 8 + 2  # the paper's figures, the claims', the sound's spectrogram, the animation
    bad = [i for i in images if not (i["complete"] and i["width"] > 0 and i["height"] > 0)]
    assert not bad, bad
    assert any(i["alt"].startswith("animation") for i in images)
    assert audio.get("how") == "played", audio
    assert audio["error"] is None and audio["readyState"] >= 3 and audio["canPlay"]
    from eulerdisk.analysis.sound import DEFAULT_SPEED

    assert audio["duration"] == pytest.approx(3.0 / DEFAULT_SPEED, abs=0.01)  # the quick run, DEFAULT_SPEED x faster
    assert audio["ended"] and audio["currentTime"] == pytest.approx(audio["duration"], abs=0.01)
    assert errors == [], errors


def test_the_browser_check_can_fail(tmp_path, driver):
    """A page with a broken image, an unplayable audio element and a console error is caught."""
    page = tmp_path / "broken.html"
    page.write_text('<!DOCTYPE html><html><head><link rel="icon" href="data:,"></head><body>'
                    '<img alt="bad" src="data:image/png;base64,AAAA">'
                    '<audio controls src="data:audio/wav;base64,AAAA"></audio>'
                    '<script>console.error("deliberate")</script></body></html>')
    images, audio, errors = _check(driver, page.resolve().as_uri())
    assert images and images[0]["width"] == 0
    assert audio.get("how") != "played"
    assert any("deliberate" in e["message"] for e in errors)
