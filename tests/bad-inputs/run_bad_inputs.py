#!/usr/bin/python3
"""Runs the bad-input cases of tests/bad-inputs/cases.json against a radar4d binary.

    run_bad_inputs.py RADAR4D SOURCE_DIR [--jobs N] [--filter REGEX] [--verbose] [--keep]

Every case runs in a fresh temporary folder {tmp} (also its working directory) holding a copy
of this folder at {tmp}/inputs ({case_dir}), so a tool that changed its input cannot damage
the source tree. A case passes when the command
  - finishes within its timeout (a hang is a failure) and is not killed by a signal
    (no negative return code, no exit code >= 128, no "terminate called" on stderr),
  - exits with the expected code (2 for bad input),
  - writes exactly one "radar4d: error:" line and its stderr matches the case's regex,
  - leaves {tmp} as it found it: no new file anywhere (no partial output; a path named in
    "no_output" may exist only as an empty folder) and no input changed or removed.
Cases with "known_failure" still run; a failure is reported as XFAIL, a pass as XPASS
(which fails the run, so the marker gets removed once the tool is fixed).
Python 3 standard library only."""
import argparse
import concurrent.futures
import hashlib
import json
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

HERE = pathlib.Path(__file__).resolve().parent
SKIP_COPY = {"run_bad_inputs.py", "make_fixtures.py", "cases.json", "README.md", "__pycache__"}
ERROR_LINE = re.compile(r"^radar4d: error: ", re.M)
CRASH_TEXT = ("terminate called", "Segmentation fault", "Aborted (core dumped)", "AddressSanitizer",
              "runtime error:", "Assertion `")


class CaseError(Exception):
    """A failure of the case itself (bad setup, bad manifest), reported as FAIL."""


def substitute(value, names):
    if isinstance(value, list):
        return [substitute(v, names) for v in value]
    if isinstance(value, dict):
        return {k: substitute(v, names) for k, v in value.items()}
    if isinstance(value, str):
        for key, replacement in names.items():
            value = value.replace("{" + key + "}", replacement)
        return value
    return value


def snapshot(root):
    """path (relative) -> ('d',) for folders, ('f', size, sha1) for files, ('l', target) for links."""
    state = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for name in dirnames + filenames:
            path = os.path.join(dirpath, name)
            rel = os.path.relpath(path, root)
            if os.path.islink(path):
                state[rel] = ("l", os.readlink(path))
            elif os.path.isdir(path):
                state[rel] = ("d",)
            else:
                with open(path, "rb") as f:
                    state[rel] = ("f", os.path.getsize(path), hashlib.sha1(f.read()).hexdigest())
    return state


def describe_leftovers(before, after, allowed_empty_dirs):
    problems = []
    new = sorted(set(after) - set(before))
    # A folder named in no_output may be left only if nothing at all is inside it.
    tolerated = {p for p in new if p in allowed_empty_dirs and after[p] == ("d",)
                 and not any(q.startswith(p + os.sep) for q in new)}
    left = [p for p in new if p not in tolerated]
    if left:
        shown = ", ".join(p + ("/" if after[p] == ("d",) else "") for p in left[:6])
        problems.append(f"left behind {len(left)} new path(s): {shown}" + (" ..." if len(left) > 6 else ""))
    changed = sorted(p for p in set(before) & set(after) if before[p] != after[p])
    if changed:
        problems.append("changed input(s): " + ", ".join(changed[:6]))
    removed = sorted(set(before) - set(after))
    if removed:
        problems.append("removed input(s): " + ", ".join(removed[:6]))
    return problems


class Fixtures:
    """Valid outputs several cases start from (a simulated frame, a small dataset), each made
    once per run with the radar4d binary and copied into the cases that use it."""

    def __init__(self, spec, names, root):
        self.spec = spec
        self.names = names
        self.root = root
        self.made = {}
        self.lock = threading.Lock()

    def get(self, name):
        with self.lock:
            if name not in self.made:
                self.made[name] = self._make(name)
            ok, value = self.made[name]
        if not ok:
            raise CaseError(f"fixture '{name}' could not be made: {value}")
        return value

    def _make(self, name):
        if name not in self.spec:
            return False, "not declared in the manifest's fixtures"
        out = os.path.join(self.root, name)
        command = substitute(self.spec[name], dict(self.names, fixture=out))
        try:
            done = subprocess.run(command, cwd=self.root, stdin=subprocess.DEVNULL, capture_output=True,
                                  text=True, errors="replace", timeout=120)
        except subprocess.TimeoutExpired:
            return False, "timed out after 120 s"
        if done.returncode != 0:
            return False, f"exit code {done.returncode}: {done.stderr.strip()[-400:]}"
        return True, out


def unreplaced(value):
    """The placeholders left in a substituted step or command (a typo in the manifest)."""
    return sorted(set(re.findall(r"\{[a-z_]+\}", json.dumps(value))))


def run_setup(step, names, fixtures, tmp):
    s = substitute(step, names)
    if unreplaced(s):
        raise CaseError(f"unknown placeholder(s) {', '.join(unreplaced(s))} in setup step {step}")
    for key in ("to", "patch", "remove"):  # setup writes only inside the case's temporary folder
        if key in s and not os.path.realpath(s[key]).startswith(os.path.realpath(tmp) + os.sep):
            raise CaseError(f"setup step {step} writes outside {{tmp}}: {s[key]}")
    if "fixture" in s:
        shutil.copytree(fixtures.get(s["fixture"]), s["to"], symlinks=True)
    elif "copy" in s:
        os.makedirs(os.path.dirname(s["to"]) or ".", exist_ok=True)
        if os.path.isdir(s["copy"]):
            shutil.copytree(s["copy"], s["to"], symlinks=True, dirs_exist_ok=True)
        else:
            shutil.copyfile(s["copy"], s["to"])
    elif "patch" in s:
        with open(s["patch"], "r+b") as f:
            f.seek(s["offset"])
            if "hex" in s:
                f.write(bytes.fromhex(s["hex"]))
            else:  # "xor": flip bits of the bytes there
                mask = bytes.fromhex(s["xor"])
                old = f.read(len(mask))
                f.seek(s["offset"])
                f.write(bytes(a ^ b for a, b in zip(old, mask)))
    elif "remove" in s:
        target = s["remove"]
        shutil.rmtree(target) if os.path.isdir(target) else os.remove(target)
    elif "run" in s:
        done = subprocess.run(s["run"], cwd=tmp, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                              errors="replace", timeout=120)
        if done.returncode != 0:
            raise CaseError(f"setup command {s['run']} exited {done.returncode}: {done.stderr.strip()[-300:]}")
    else:
        raise CaseError(f"unknown setup step {step}")


def run_command(command, cwd, timeout):
    """(returncode or None on timeout, stdout, stderr, seconds); kills the whole process group."""
    start = time.monotonic()
    proc = subprocess.Popen(command, cwd=cwd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, start_new_session=True)
    try:
        out, err = proc.communicate(timeout=timeout)
        code = proc.returncode
    except subprocess.TimeoutExpired:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        out, err = proc.communicate()
        code = None
    return code, out.decode(errors="replace"), err.decode(errors="replace"), time.monotonic() - start


def check_case(case, args, fixtures, defaults):
    """Returns (problems, stderr, seconds); an empty problem list is a pass."""
    tmp = tempfile.mkdtemp(prefix="bad-input-")
    try:
        inputs = os.path.join(tmp, "inputs")
        shutil.copytree(HERE, inputs, symlinks=True, ignore=lambda d, names: [n for n in names if n in SKIP_COPY])
        names = {"radar4d": args.radar4d, "src": args.source_dir, "case_dir": inputs, "tmp": tmp,
                 "python": sys.executable}
        for step in case.get("setup", []):
            run_setup(step, names, fixtures, tmp)
        command = substitute(case["command"], names)
        if unreplaced(command):
            raise CaseError(f"unknown placeholder(s) {', '.join(unreplaced(command))} in the command")
        before = snapshot(tmp)
        timeout = case.get("timeout", defaults["timeout"])
        code, _out, err, seconds = run_command(command, tmp, timeout)
        after = snapshot(tmp)

        problems = []
        expected_code = case.get("exit_code", 2)
        if code is None:
            problems.append(f"hang: killed after {timeout} s")
        elif code < 0:
            problems.append(f"crash: killed by signal {-code} ({signal.Signals(-code).name})")
        elif code >= 128:
            problems.append(f"crash: exit code {code} (a signal?)")
        elif code != expected_code:
            problems.append(f"exit code {code}, expected {expected_code}")
        crash_text = [t for t in CRASH_TEXT if t in err]
        if crash_text:
            problems.append("crash text on stderr: " + ", ".join(repr(t) for t in crash_text))
        if expected_code != 0:
            pattern = case["stderr"]
            if not re.search(pattern, err, re.M):
                got = ERROR_LINE.search(err)
                got = err[got.start():].splitlines()[0][:240] if got else (err.strip().splitlines() or ["nothing"])[-1][:240]
                problems.append(f"stderr does not match /{pattern}/ (got: {got})")
            count = len(ERROR_LINE.findall(err))
            if count != 1:
                problems.append(f"{count} 'radar4d: error:' lines, expected exactly one")
            allowed = {os.path.relpath(p, tmp) for p in substitute(case.get("no_output", []), names)}
            problems += describe_leftovers(before, after, allowed)
        return problems, err, seconds
    except CaseError as e:
        return [str(e)], "", 0.0
    except (OSError, subprocess.SubprocessError, KeyError, ValueError) as e:  # a broken case, not a crash of the runner
        return [f"case error: {type(e).__name__}: {e}"], "", 0.0
    finally:
        if args.keep:
            print(f"  kept {tmp}", flush=True)
        else:
            shutil.rmtree(tmp, ignore_errors=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("radar4d", help="the radar4d binary")
    parser.add_argument("source_dir", help="the repository root (scenes/, assets/)")
    parser.add_argument("--manifest", default=str(HERE / "cases.json"))
    parser.add_argument("--jobs", "-j", type=int, default=int(os.environ.get("BAD_INPUTS_JOBS", "2")),
                        help="cases run at once (default 2, or $BAD_INPUTS_JOBS)")
    parser.add_argument("--filter", "-k", default="", help="run only cases whose name matches this regex")
    parser.add_argument("--verbose", "-v", action="store_true", help="print stderr of failing cases")
    parser.add_argument("--keep", action="store_true", help="keep the temporary folders")
    args = parser.parse_args()
    args.radar4d = os.path.abspath(args.radar4d)
    args.source_dir = os.path.abspath(args.source_dir)
    if not os.access(args.radar4d, os.X_OK):
        sys.exit(f"run_bad_inputs.py: {args.radar4d} is not an executable")

    manifest = json.loads(pathlib.Path(args.manifest).read_text())
    defaults = {"timeout": 60, **manifest.get("defaults", {})}
    cases = [c for c in manifest["cases"] if re.search(args.filter, c["name"])]
    seen = set()
    for c in manifest["cases"]:
        where = f"run_bad_inputs.py: {args.manifest}: case {c.get('name', '?')}"
        if "name" not in c or "command" not in c:
            sys.exit(f"{where}: needs a name and a command")
        if c["name"] in seen:
            sys.exit(f"{where}: duplicate name")
        seen.add(c["name"])
        if c.get("exit_code", 2) != 0 and "stderr" not in c:
            sys.exit(f"{where}: a failing case needs a stderr regex")
        try:
            re.compile(c.get("stderr", ""))
        except re.error as e:
            sys.exit(f"{where}: bad stderr regex: {e}")
        if not c.get("file", "(").startswith("(") and not (HERE / c["file"]).exists():
            sys.exit(f"{where}: its file {c['file']} does not exist in {HERE}")

    fixture_root = tempfile.mkdtemp(prefix="bad-input-fixtures-")
    fixtures = Fixtures(manifest.get("fixtures", {}),
                        {"radar4d": args.radar4d, "src": args.source_dir, "python": sys.executable}, fixture_root)
    start = time.monotonic()
    counts = {"PASS": 0, "FAIL": 0, "XFAIL": 0, "XPASS": 0}

    def one(case):
        problems, err, seconds = check_case(case, args, fixtures, defaults)
        known = case.get("known_failure")
        if problems:
            verdict = "XFAIL" if known else "FAIL"
        else:
            verdict = "XPASS" if known else "PASS"
        line = f"{verdict:5} {case['name']} ({seconds:.1f} s)"
        if problems:
            line += ": " + "; ".join(problems)
        if verdict == "XFAIL":
            line += f"  [known failure: {known}]"
        if verdict == "XPASS":
            line += f": passes now; remove its known_failure ({known})"
        if args.verbose and problems:
            line += "".join("\n      | " + text for text in err.strip().splitlines()[-8:])
        return verdict, line

    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            for future in [pool.submit(one, c) for c in cases]:  # printed in manifest order
                verdict, line = future.result()
                counts[verdict] += 1
                print(line, flush=True)
    finally:
        shutil.rmtree(fixture_root, ignore_errors=True)

    total = sum(counts.values())
    print(f"\n{total} cases in {time.monotonic() - start:.1f} s: {counts['PASS']} passed, {counts['FAIL']} failed, "
          f"{counts['XFAIL']} known failures (XFAIL), {counts['XPASS']} unexpected passes (XPASS)")
    return 1 if counts["FAIL"] or counts["XPASS"] or total == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
