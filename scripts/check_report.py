#!/usr/bin/python3
"""Opens an hvio report.html in headless Chromium and checks it from the page itself.

  check_report.py REPORT_HTML [--screenshot PNG] [--min-images N] [--expect TEXT ...] [--no-sort]

Chromium is driven over the DevTools protocol on a pipe (--remote-debugging-pipe: commands on its
fd 3, replies on fd 4, each a NUL-terminated JSON message), so nothing listens on a port. The page
must show every image decoded (naturalWidth > 0), at least N of them; every table must have body
rows; a click on a header of a sortable table must sort its rows by that column, ascending then
descending (--no-sort: a page without a numeric column, such as one of failed runs); the console must hold no error or uncaught exception, and the page must not have
fetched anything but itself. Each --expect TEXT must be in the page's text. --screenshot saves
the whole page. Exit 0 when all hold, 1 with the failed checks listed, 2 on bad usage.
"""
import argparse
import base64
import fcntl
import json
import os
import select
import shutil
import subprocess
import sys
import tempfile
import time

TIMEOUT_S = 60

# Runs in the page: per image its alt, whether it decoded and its width; per table its body rows.
INSPECT = """(() => ({
  images: Array.from(document.images).map(i => [i.alt, i.complete, i.naturalWidth]),
  tables: Array.from(document.querySelectorAll('table')).map(
      t => (t.tBodies.length ? t.tBodies[0].rows.length : t.rows.length)),
  text: document.body.innerText,
}))()"""

# Runs in the page: for the first sortable table with a column of numbers (at least two distinct;
# empty and "n/a" cells allowed), clicks that header twice and returns the column (null for a
# missing cell) before and after each click.
SORT = """(() => {
  const value = c => {
    const t = c ? c.textContent.trim() : '';
    return t === '' || t === 'n/a' ? null : parseFloat(t.replace(/^[\\[(<]\\s*/, ''));
  };
  for (const t of document.querySelectorAll('table.sortable')) {
    const heads = t.tHead.rows[0].cells;
    const read = col => Array.from(t.tBodies[0].rows).map(r => value(r.cells[col]));
    for (let col = 0; col < heads.length; ++col) {
      const v = read(col);
      const numbers = v.filter(x => x !== null);
      if (numbers.some(isNaN) || new Set(numbers).size < 2) continue;
      heads[col].click();
      const first = read(col);
      heads[col].click();
      return {header: heads[col].textContent, before: v, first: first, second: read(col)};
    }
  }
  return null;
})()"""


def sorted_column(values, reverse):
    """values sorted, missing (None) last whichever the direction."""
    return sorted(v for v in values if v is not None)[::-1 if reverse else 1] + \
        [None] * sum(v is None for v in values)


class Chromium:
    def __init__(self, binary, profile):
        to_chrome_r, self.to_chrome = os.pipe()
        self.from_chrome, from_chrome_w = os.pipe()

        def wire_fds():  # in the child: its fd 3 reads commands, fd 4 writes replies
            # The pipes are close-on-exec (Python's default); their copies on 3 and 4 are not.
            a = fcntl.fcntl(to_chrome_r, fcntl.F_DUPFD_CLOEXEC, 10)
            b = fcntl.fcntl(from_chrome_w, fcntl.F_DUPFD_CLOEXEC, 10)
            os.dup2(a, 3)
            os.dup2(b, 4)

        self.proc = subprocess.Popen(
            [binary, "--headless", "--no-sandbox", "--disable-gpu", "--remote-debugging-pipe",
             "--no-first-run", "--user-data-dir=" + profile, "--window-size=1280,900",
             "about:blank"],
            close_fds=False, preexec_fn=wire_fds,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self.buffer = b""
        self.next_id = 0
        self.events = []

    def send(self, method, params=None, session=None):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self.to_chrome, json.dumps(message).encode() + b"\0")
        return self.wait(lambda m: m.get("id") == self.next_id)

    def wait(self, matches):
        deadline = time.monotonic() + TIMEOUT_S
        while True:
            while b"\0" in self.buffer:
                raw, self.buffer = self.buffer.split(b"\0", 1)
                message = json.loads(raw)
                if "method" in message:
                    self.events.append(message)
                if matches(message):
                    if "error" in message:
                        raise RuntimeError("DevTools: %s" % message["error"])
                    return message
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self.from_chrome], [], [], left)[0]:
                raise RuntimeError("Chromium did not answer within %d s" % TIMEOUT_S)
            chunk = os.read(self.from_chrome, 1 << 20)
            if not chunk:
                raise RuntimeError("Chromium closed the pipe")
            self.buffer += chunk

    def close(self):
        try:
            os.write(self.to_chrome, json.dumps({"id": 0, "method": "Browser.close"}).encode() +
                     b"\0")
            self.proc.wait(timeout=10)
        except (OSError, subprocess.TimeoutExpired):
            self.proc.kill()
            self.proc.wait()


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("report")
    parser.add_argument("--screenshot", default="")
    parser.add_argument("--min-images", type=int, default=0)
    parser.add_argument("--expect", action="append", default=[])
    parser.add_argument("--no-sort", action="store_true")
    args = parser.parse_args()
    if not os.path.isfile(args.report):
        print("check_report.py: no file %s" % args.report, file=sys.stderr)
        return 2
    binary = shutil.which("chromium") or shutil.which("chromium-browser")
    if not binary:
        print("check_report.py: no chromium (Debian: apt-get install chromium)", file=sys.stderr)
        return 2
    url = "file://" + os.path.abspath(args.report)
    failures = []
    with tempfile.TemporaryDirectory() as profile:
        chrome = Chromium(binary, profile)
        try:
            target = chrome.send("Target.createTarget", {"url": "about:blank"})["result"]
            session = chrome.send("Target.attachToTarget",
                                  {"targetId": target["targetId"], "flatten": True})
            session = session["result"]["sessionId"]
            for domain in ("Page", "Runtime", "Log", "Network"):
                chrome.send(domain + ".enable", session=session)
            chrome.send("Page.navigate", {"url": url}, session=session)
            chrome.wait(lambda m: m.get("method") == "Page.loadEventFired")

            def evaluate(expression):
                reply = chrome.send("Runtime.evaluate", {"expression": expression,
                                                         "returnByValue": True,
                                                         "awaitPromise": True}, session=session)
                if "exceptionDetails" in reply["result"]:
                    raise RuntimeError("page script failed: %s" % reply["result"]["exceptionDetails"])
                return reply["result"]["result"].get("value")

            page = evaluate(INSPECT)
            broken = [alt for alt, complete, width in page["images"] if not complete or width <= 0]
            if broken:
                failures.append("images that did not decode: %s" % broken)
            if len(page["images"]) < args.min_images:
                failures.append("%d images, expected at least %d" %
                                (len(page["images"]), args.min_images))
            if not page["tables"] or min(page["tables"]) == 0:
                failures.append("tables and their rows: %s" % page["tables"])
            for text in args.expect:
                if text not in page["text"]:
                    failures.append("the page does not say '%s'" % text)
            sort = None if args.no_sort else evaluate(SORT)
            if sort is None and not args.no_sort:
                failures.append("no sortable table with a numeric column to click")
            elif sort and (sort["first"] != sorted_column(sort["before"], False) or
                           sort["second"] != sorted_column(sort["before"], True)):
                failures.append("clicking '%s' did not sort: %s" % (sort["header"], sort))
            if args.screenshot:
                shot = chrome.send("Page.captureScreenshot",
                                   {"format": "png", "captureBeyondViewport": True},
                                   session=session)
                with open(args.screenshot, "wb") as f:
                    f.write(base64.b64decode(shot["result"]["data"]))
            for e in chrome.events:
                p = e.get("params", {})
                if e["method"] == "Runtime.exceptionThrown":
                    failures.append("uncaught exception: %s" % p["exceptionDetails"].get("text"))
                elif e["method"] == "Runtime.consoleAPICalled" and p.get("type") == "error":
                    failures.append("console error: %s" % p.get("args"))
                elif e["method"] == "Log.entryAdded" and p["entry"].get("level") == "error":
                    failures.append("console error: %s" % p["entry"].get("text"))
                elif e["method"] == "Network.requestWillBeSent" and \
                        not p["request"]["url"].startswith(("data:", url)):
                    failures.append("fetched %s" % p["request"]["url"])
            summary = "%s: %d images, %d tables (%d rows), sorted by '%s'" % (
                args.report, len(page["images"]), len(page["tables"]), sum(page["tables"]),
                sort["header"] if sort else "-")
        except RuntimeError as e:
            failures.append(str(e))
            summary = args.report
        finally:
            chrome.close()
    if failures:
        print("check_report.py: %s\n  " % summary + "\n  ".join(failures), file=sys.stderr)
        return 1
    print(summary)
    return 0


if __name__ == "__main__":
    sys.exit(main())
