"""A minimal W3C WebDriver client for Debian's chromium and chromedriver (Python standard
library only), and a PNG reader for the screenshots it takes. Used by the replay browser test
and by scripts/replay_frame_rate.py."""
import base64
import json
import os
import shutil
import socket
import struct
import subprocess
import tempfile
import time
import urllib.error
import urllib.request
import zlib


class WebDriverError(RuntimeError):
    pass


def find_browser():
    """(chromium, chromedriver) paths, or None when either is missing."""
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    return (chromium, driver) if chromium and driver else None


class Browser:
    """One headless chromium session. Use as a context manager."""

    def __init__(self, width=1400, height=900, timeout=60):
        found = find_browser()
        if not found:
            raise WebDriverError("chromium and chromedriver are not installed (scripts/setup.sh installs them)")
        self.chromium, driver = found
        self.timeout = timeout
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        self.port = s.getsockname()[1]
        s.close()
        self.profile = tempfile.mkdtemp(prefix="cti-chromium-")
        self.driver = subprocess.Popen([driver, f"--port={self.port}"], stdout=subprocess.DEVNULL,
                                       stderr=subprocess.DEVNULL)
        deadline = time.time() + 20
        while True:
            try:
                self._req("GET", "/status")
                break
            except (urllib.error.URLError, ConnectionError, OSError):
                if time.time() > deadline or self.driver.poll() is not None:
                    self.close()
                    raise WebDriverError("chromedriver did not start")
                time.sleep(0.1)
        args = ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                f"--window-size={width},{height}", f"--user-data-dir={self.profile}",
                "--force-device-scale-factor=1", "--hide-scrollbars"]
        caps = {"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:loggingPrefs": {"browser": "ALL"},
            "goog:chromeOptions": {"binary": self.chromium, "args": args}}}}
        value = self._req("POST", "/session", caps)
        if "sessionId" not in value:
            self.close()
            raise WebDriverError(f"no browser session: {value}")
        self.sid = value["sessionId"]
        self._req("POST", f"/session/{self.sid}/timeouts", {"script": timeout * 1000, "pageLoad": timeout * 1000})

    def _req(self, method, path, body=None):
        data = None if body is None else json.dumps(body).encode()
        r = urllib.request.Request(f"http://127.0.0.1:{self.port}{path}", data=data, method=method,
                                   headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(r, timeout=self.timeout) as f:
                reply = json.loads(f.read())
        except urllib.error.HTTPError as e:
            reply = json.loads(e.read() or b"{}")
            raise WebDriverError(f"{method} {path}: {reply.get('value', reply)}")
        return reply.get("value")

    def open(self, path_or_url):
        url = path_or_url if "://" in path_or_url else "file://" + os.path.abspath(path_or_url)
        self._req("POST", f"/session/{self.sid}/url", {"url": url})

    def run(self, script, *args):
        """Runs `script` as a function body in the page and returns what it returns."""
        return self._req("POST", f"/session/{self.sid}/execute/sync", {"script": script, "args": list(args)})

    def run_async(self, script, *args):
        """Runs `script` with a callback after `args` (arguments[arguments.length - 1]); returns
        what it is called with."""
        return self._req("POST", f"/session/{self.sid}/execute/async", {"script": script, "args": list(args)})

    def wait_for(self, expression, timeout=30):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if self.run(f"return !!({expression});"):
                return
            time.sleep(0.05)
        raise WebDriverError(f"timed out waiting for {expression}")

    def console(self):
        """Browser log entries since the last call: [{level, message, source}]."""
        return self._req("POST", f"/session/{self.sid}/se/log", {"type": "browser"}) or []

    def screenshot(self):
        """The viewport as PNG bytes."""
        return base64.b64decode(self._req("GET", f"/session/{self.sid}/screenshot"))

    def close(self):
        if getattr(self, "sid", None):
            try:
                self._req("DELETE", f"/session/{self.sid}")
            except Exception:
                pass
            self.sid = None
        if self.driver.poll() is None:
            self.driver.terminate()
            try:
                self.driver.wait(10)
            except subprocess.TimeoutExpired:
                self.driver.kill()
        shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def read_png(data):
    """(width, height, rows) of an 8-bit RGB or RGBA PNG, rows as lists of (r, g, b) tuples."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                raise ValueError(f"unsupported PNG (depth {depth}, colour type {colour}, interlace {interlace})")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        prev = line
    return width, height, rows
