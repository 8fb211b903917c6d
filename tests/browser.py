"""A tiny Chrome DevTools Protocol client: headless Chromium over a pipe.

``Browser().load(path)`` opens a page, waits for its load event, and returns
what the tests check: a full-page PNG screenshot, the value of a JavaScript
expression evaluated in the page, and every console error (script errors,
``console.error`` and resources that failed to load). Chromium talks CDP on
file descriptors 3 and 4 (``--remote-debugging-pipe``): JSON messages, each
ending in a NUL byte; no websocket library is needed.
"""

from __future__ import annotations

import base64
import json
import os
import select
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

CANDIDATES = ("chromium", "chromium-browser", "google-chrome")
TIMEOUT = 60.0  # seconds for any one answer


def chromium() -> str | None:
    """The Chromium executable on PATH, or None."""
    return next((p for p in map(shutil.which, CANDIDATES) if p), None)


@dataclass
class Page:
    """What a loaded page showed."""

    screenshot: bytes
    value: Any
    errors: list[str] = field(default_factory=list)


class Browser:
    """One headless Chromium process; use as a context manager."""

    def __init__(self, width: int = 1280, height: int = 900) -> None:
        exe = chromium()
        if exe is None:
            raise FileNotFoundError("no chromium on PATH")
        self.profile = tempfile.TemporaryDirectory(prefix="hopsim-chromium-")
        to_browser, self._write = os.pipe()
        self._read, from_browser = os.pipe()
        os.set_inheritable(to_browser, True)  # dup2 onto itself keeps the flag
        os.set_inheritable(from_browser, True)
        self.proc = subprocess.Popen(
            [
                exe,
                "--headless",
                "--no-sandbox",  # root in CI containers
                "--disable-gpu",
                "--no-first-run",
                "--remote-debugging-pipe",
                f"--user-data-dir={self.profile.name}",
                f"--window-size={width},{height}",
            ],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            # the pipes become fds 3 and 4 of the child; dup2 leaves them inheritable,
            # and close_fds=False keeps them (Python's own fds are close-on-exec)
            close_fds=False,
            preexec_fn=lambda: (os.dup2(to_browser, 3), os.dup2(from_browser, 4)),
        )
        os.close(to_browser)
        os.close(from_browser)
        self._buffer = b""
        self._next_id = 0
        self.events: list[dict[str, Any]] = []

    def __enter__(self) -> Browser:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the browser (politely, then by force) and its pipes."""
        if self.proc.poll() is None:
            try:
                self._send("Browser.close")
                self.proc.wait(timeout=10)
            except (OSError, TimeoutError, subprocess.TimeoutExpired):
                self.proc.kill()
                self.proc.wait()
        os.close(self._write)
        os.close(self._read)
        self.profile.cleanup()

    def _send(self, method: str, session: str | None = None, **params: Any) -> int:
        self._next_id += 1
        msg: dict[str, Any] = {"id": self._next_id, "method": method, "params": params}
        if session:
            msg["sessionId"] = session
        os.write(self._write, json.dumps(msg).encode() + b"\0")
        return self._next_id

    def _message(self) -> dict[str, Any]:
        while b"\0" not in self._buffer:
            ready, _, _ = select.select([self._read], [], [], TIMEOUT)
            chunk = os.read(self._read, 1 << 20) if ready else b""
            if not chunk:
                raise TimeoutError("chromium sent nothing (exited, or no answer in time)")
            self._buffer += chunk
        raw, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(raw)

    def call(self, method: str, session: str | None = None, **params: Any) -> dict[str, Any]:
        """Send a command and return its result; events meanwhile are kept."""
        wanted = self._send(method, session, **params)
        while True:
            msg = self._message()
            if msg.get("id") == wanted:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            self.events.append(msg)

    def _wait_for(self, method: str) -> None:
        while not any(e.get("method") == method for e in self.events):
            self.events.append(self._message())

    def load(self, path: Path, expression: str = "null") -> Page:
        """Open ``path``, wait for its load event, evaluate ``expression``,
        and take a screenshot of the whole page."""
        self.events.clear()
        target = self.call("Target.createTarget", url="about:blank")["targetId"]
        session = self.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            self.call(f"{domain}.enable", session)
        self.call("Page.navigate", session, url=path.resolve().as_uri())
        self._wait_for("Page.loadEventFired")
        value = self.call("Runtime.evaluate", session, expression=expression, returnByValue=True)[
            "result"
        ].get("value")
        size = self.call("Page.getLayoutMetrics", session)["cssContentSize"]
        clip = {"x": 0, "y": 0, "width": size["width"], "height": size["height"], "scale": 1}
        shot = self.call(
            "Page.captureScreenshot", session, format="png", clip=clip, captureBeyondViewport=True
        )["data"]
        self.call("Target.closeTarget", targetId=target)
        return Page(base64.b64decode(shot), value, console_errors(self.events))


def console_errors(events: list[dict[str, Any]]) -> list[str]:
    """The errors among CDP events: exceptions, ``console.error``, failed loads."""
    errors = []
    for e in events:
        p = e.get("params", {})
        if e.get("method") == "Runtime.exceptionThrown":
            errors.append(p["exceptionDetails"].get("text", "exception"))
        elif e.get("method") == "Runtime.consoleAPICalled" and p.get("type") == "error":
            errors.append(" ".join(str(a.get("value", a.get("description"))) for a in p["args"]))
        elif e.get("method") == "Log.entryAdded" and p["entry"]["level"] == "error":
            errors.append(f"{p['entry']['text']} {p['entry'].get('url', '')}".strip())
    return errors
