#!/usr/bin/env python3
"""Opens a `vkcurves test --html` page in headless Chromium and checks it as a reviewer
uses it: every console error and uncaught exception is collected; on the first failing
case with a viewer the 4x zoom button, the slider's split line and the expected / actual
toggle are used and measured; a passing case is opened; messages are checked to wrap at
spaces only. Screenshots go to OUT_DIR. Chromium is driven through the DevTools protocol
over a pipe (--remote-debugging-pipe), so only Python's standard library is needed.

    python3 scripts/review-page.py PAGE.html OUT_DIR

Prints one JSON object {"console": [...], "checks": {...}, "screenshots": {...}} and exits
0 when the page could be driven (the caller judges the checks), 2 when it could not.
CHROMIUM names the browser binary (default: chromium).
"""
import base64
import fcntl
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

TIMEOUT = 60.0

# Runs in the page after load: uses the first failing case's viewer, measures it, and
# reports what it found. Returns a JSON-able object.
CHECKS = r"""
(async () => {
  const out = {};
  const imgs = [...document.images];
  await Promise.all(imgs.map(i => i.decode().catch(() => null)));
  out.images = imgs.length;
  out.images_loaded = imgs.filter(i => i.complete && i.naturalWidth > 0).length;
  out.dotdot_paths = document.body.innerText.includes('/../');
  // Messages wrap at spaces: no word (a run without spaces) that fits a line is split
  // over two lines, and no message overflows its box.
  let broken = 0, overflow = 0, words = 0;
  const examples = [];
  for (const m of document.querySelectorAll('.msg')) {
    const d = m.closest('details');
    const was = d ? d.open : null;
    if (d) d.open = true;
    if (m.scrollWidth > m.clientWidth + 1) overflow++;
    const walker = document.createTreeWalker(m, NodeFilter.SHOW_TEXT);
    for (let n = walker.nextNode(); n; n = walker.nextNode()) {
      const re = /\S+/g;
      let w;
      while ((w = re.exec(n.data))) {
        words++;
        const r = document.createRange();
        r.setStart(n, w.index);
        r.setEnd(n, w.index + w[0].length);
        const rects = [...r.getClientRects()].filter(x => x.width > 0);
        const tops = new Set(rects.map(x => Math.round(x.top)));
        const width = rects.reduce((s, x) => s + x.width, 0);
        if (tops.size > 1 && width < m.clientWidth * 0.9) {
          broken++;
          if (examples.length < 5) examples.push(w[0]);
        }
      }
    }
    if (d) d.open = was;
  }
  out.words = words;
  out.words_broken = broken;
  out.broken_examples = examples;
  out.messages_overflowing = overflow;
  out.word_break = getComputedStyle(document.querySelector('.msg') || document.body).wordBreak;
  const stage = document.querySelector('section.case .stage');
  if (stage) {
    const sec = stage.closest('section');
    const under = stage.querySelector('.under');
    const natural = under.naturalWidth;
    out.natural_width = natural;
    out.first_width = under.getBoundingClientRect().width;
    out.image_rendering = getComputedStyle(under).imageRendering;
    sec.querySelector('button[data-z="4"]').click();
    out.zoom4_width = under.getBoundingClientRect().width;
    out.zoom4_pressed = sec.querySelector('button[data-z="4"]').getAttribute('aria-pressed');
    const showing = () => sec.querySelector('.showing').textContent;
    const tags = () => [...stage.querySelectorAll('.tag')].map(t => t.textContent);
    const visible = e => getComputedStyle(e).display !== 'none';
    const over = stage.querySelector('.over'), line = stage.querySelector('.line');
    out.split = {showing: showing(), tags: tags(), line: visible(line)};
    sec.querySelector('button[data-m="expected"]').click();
    out.expected = {showing: showing(), tags: tags(), over: visible(over), line: visible(line),
                    pressed: sec.querySelector('button[data-m="expected"]').getAttribute('aria-pressed')};
    sec.querySelector('button[data-m="actual"]').click();
    out.actual = {showing: showing(), tags: tags(), over: visible(over), line: visible(line),
                  clip: getComputedStyle(over).clipPath};
    const slider = sec.querySelector('.slider');
    slider.value = 35;
    slider.dispatchEvent(new Event('input'));
    out.after_slider = {showing: showing(), line: visible(line)};
    const s = stage.getBoundingClientRect(), l = line.getBoundingClientRect();
    out.line_at = (l.left + l.width / 2 - s.left) / s.width;
    sec.scrollIntoView();
    const r = sec.getBoundingClientRect();
    const u = under.getBoundingClientRect();
    out.failing_clip = {x: r.left + scrollX, y: r.top + scrollY, width: r.width, height: r.height};
    out.stage_in_clip = {x: u.left - r.left, y: u.top - r.top, width: u.width, height: u.height};
    out.line_color = getComputedStyle(line).backgroundColor;
  }
  const d = document.querySelector('details');
  if (d) {
    d.open = true;
    const t = d.querySelector('img');
    out.thumbnail = t ? {loaded: t.complete && t.naturalWidth > 0,
                         width: t.getBoundingClientRect().width} : null;
    d.scrollIntoView();
    const r = d.getBoundingClientRect();
    out.passing_clip = {x: r.left + scrollX, y: r.top + scrollY, width: r.width, height: r.height};
  }
  return out;
})()
"""


class Browser:
    def __init__(self, binary):
        to_child_r, self.to_child = os.pipe()
        self.from_child, from_child_w = os.pipe()
        self.profile = tempfile.mkdtemp(prefix="vkcurves-chromium-")

        def fds():
            # The protocol's pipe is fd 3 (commands) and fd 4 (replies) in the browser.
            a = fcntl.fcntl(to_child_r, fcntl.F_DUPFD, 10)
            b = fcntl.fcntl(from_child_w, fcntl.F_DUPFD, 10)
            os.dup2(a, 3)
            os.dup2(b, 4)

        self.proc = subprocess.Popen(
            [binary, "--headless", "--remote-debugging-pipe", "--no-sandbox",
             "--disable-gpu", "--no-first-run", "--no-default-browser-check",
             "--hide-scrollbars", "--force-device-scale-factor=1",
             "--user-data-dir=" + self.profile, "about:blank"],
            preexec_fn=fds, close_fds=False,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_child_r)
        os.close(from_child_w)
        self.buf = b""
        self.next_id = 0
        self.events = []

    def send(self, method, params=None, session=None):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self.to_child, json.dumps(msg).encode() + b"\0")
        return self.wait(lambda m: m.get("id") == self.next_id, method)

    def read(self, deadline):
        while b"\0" not in self.buf:
            if time.time() > deadline:
                raise TimeoutError("no reply from Chromium")
            chunk = os.read(self.from_child, 1 << 20)
            if not chunk:
                raise EOFError("Chromium closed the pipe")
            self.buf += chunk
        msg, self.buf = self.buf.split(b"\0", 1)
        return json.loads(msg)

    def wait(self, match, what):
        deadline = time.time() + TIMEOUT
        while True:
            m = self.read(deadline)
            if match(m):
                if "error" in m:
                    raise RuntimeError(f"{what}: {m['error']}")
                return m
            if "method" in m:
                self.events.append(m)

    def close(self):
        try:
            self.send("Browser.close")
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        shutil.rmtree(self.profile, ignore_errors=True)


def console_errors(events):
    errors = []
    for e in events:
        m, p = e.get("method"), e.get("params", {})
        if m == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            errors.append("exception: " + d.get("exception", {}).get("description", d.get("text", "")))
        elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            args = [a.get("value", a.get("description", "")) for a in p.get("args", [])]
            errors.append("console." + p["type"] + ": " + " ".join(map(str, args)))
        elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            errors.append("log: " + p["entry"].get("text", ""))
    return errors


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    page, out_dir = os.path.abspath(argv[1]), argv[2]
    os.makedirs(out_dir, exist_ok=True)
    b = Browser(os.environ.get("CHROMIUM", "chromium"))
    try:
        target = b.send("Target.createTarget", {"url": "about:blank"})["result"]["targetId"]
        s = b.send("Target.attachToTarget", {"targetId": target, "flatten": True})["result"]["sessionId"]
        for method in ("Runtime.enable", "Log.enable", "Page.enable"):
            b.send(method, session=s)
        b.send("Emulation.setDeviceMetricsOverride",
               {"width": 1280, "height": 900, "deviceScaleFactor": 1, "mobile": False}, session=s)
        b.send("Page.navigate", {"url": "file://" + page}, session=s)
        if not any(e.get("method") == "Page.loadEventFired" for e in b.events):
            b.wait(lambda m: m.get("method") == "Page.loadEventFired", "page load")
        r = b.send("Runtime.evaluate", {"expression": CHECKS, "awaitPromise": True,
                                        "returnByValue": True}, session=s)["result"]
        if "exceptionDetails" in r:
            checks = {"script_error": r["exceptionDetails"].get("exception", {}).get("description")}
        else:
            checks = r["result"].get("value", {})
        shots = {}
        for name, clip in (("failing-4x-split.png", checks.get("failing_clip")),
                           ("passing-opened.png", checks.get("passing_clip"))):
            if clip:
                png = b.send("Page.captureScreenshot",
                             {"format": "png", "captureBeyondViewport": True,
                              "clip": dict(clip, scale=1)}, session=s)["result"]["data"]
                path = os.path.join(out_dir, name)
                with open(path, "wb") as f:
                    f.write(base64.b64decode(png))
                shots[name] = path
        path = os.path.join(out_dir, "page-top.png")
        b.send("Runtime.evaluate", {"expression": "scrollTo(0, 0)"}, session=s)
        png = b.send("Page.captureScreenshot", {"format": "png"}, session=s)["result"]["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(png))
        shots["page-top.png"] = path
        # Events that arrive late (a console error from a timer) come before this reply.
        time.sleep(0.3)
        b.send("Runtime.evaluate", {"expression": "1"}, session=s)
        print(json.dumps({"console": console_errors(b.events), "checks": checks,
                          "screenshots": shots}))
        return 0
    except (TimeoutError, EOFError, RuntimeError, KeyError, OSError) as e:
        print(f"review-page: driving Chromium failed: {e}", file=sys.stderr)
        return 2
    finally:
        b.close()


if __name__ == "__main__":
    sys.exit(main(sys.argv))
