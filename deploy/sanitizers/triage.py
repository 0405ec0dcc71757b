#!/usr/bin/env python3
"""Sorts ThreadSanitizer reports into ours and third-party ones.

usage: triage.py REPORT_FILE...

Fast DDS (and its allocator, foonathan) is not instrumented, so TSan sees its
locks and none of its memory accesses, and reports lock-order cycles and
"unlock of an unlocked mutex" among Fast DDS's own mutexes (e.g. discovery
pairing a writer while the main thread creates one). Those say nothing about
our code and cannot be fixed here. A report is ours when any of its stacks
-- an access of a race, a lock acquisition of a cycle, the unlock of a mutex
misuse -- has its first frame outside the sanitizer runtime in code that is
not third-party: then our code touches the memory or holds the lock, and the
report is printed and fails the run. A suppression file cannot express this
(a `deadlock:libfastrtps` line would also hide a cycle between one of our
mutexes and one of Fast DDS's, which is exactly the kind of deadlock that a
DDS listener calling into a node can make).

Prints each report of ours whole, then one line per third-party summary with
its count; exit status 1 if any report is ours, 0 otherwise.
"""
import re
import sys
from collections import Counter

THIRD_PARTY = re.compile(r"\((?:libfastrtps|libfastcdr|libfoonathan|libyaml-cpp|libspdlog|libfmt|libtinyxml2|libssl|libcrypto)[^)]*\)")
RUNTIME = re.compile(r"\((?:libtsan|libc\.so|libstdc\+\+)[^)]*\)|tsan_interceptors|sanitizer_common")
FRAME = re.compile(r"^\s+#(\d+) ")


# The stacks that say where our code may be at fault: the accesses of a race,
# the acquisitions of a lock cycle, the top of a mutex misuse. Not the stacks
# that say where a thread, mutex or heap block was created.
RELEVANT = re.compile(r"^WARNING: ThreadSanitizer|^\s+(?:Previous )?(?:[Aa]tomic )?(?:[Ww]rite|[Rr]ead) of size|"
                      r"^\s+Mutex M\d+ (?:acquired here|previously acquired)")


def stacks(report_lines):
    """The relevant stacks of a report, each as its list of frame lines."""
    out, current, relevant = [], None, False
    for line in report_lines:
        m = FRAME.match(line)
        if m:
            if current is None and relevant:
                current = []
                out.append(current)
            if current is not None:
                current.append(line)
        else:
            current = None
            if line.strip():
                relevant = bool(RELEVANT.search(line))
    return out


def first_own_frame(stack):
    for frame in stack:
        if not RUNTIME.search(frame):
            return frame
    return None


def is_ours(report_lines):
    for stack in stacks(report_lines):
        frame = first_own_frame(stack)
        if frame is not None and not THIRD_PARTY.search(frame):
            return True
    return False


def reports(text):
    block = None
    for line in text.splitlines():
        if line.startswith("WARNING: ThreadSanitizer:"):
            block = [line]
        elif block is not None:
            block.append(line)
            if line.startswith("SUMMARY: ThreadSanitizer:"):
                yield block
                block = None


def main(paths):
    if paths[:1] in (["-h"], ["--help"]):
        print(__doc__.strip())
        return 0
    ours, foreign = [], Counter()
    for path in paths:
        with open(path, errors="replace") as f:
            for block in reports(f.read()):
                if is_ours(block):
                    ours.append((path, block))
                else:
                    kind = block[0].split("ThreadSanitizer:", 1)[1].split("(pid")[0].strip()
                    where = re.sub(r"\s*\(/[^)]*\)", "", block[-1].split(" in ", 1)[-1])
                    foreign[f"{kind} in {where}"] += 1
    for path, block in ours:
        print(f"==== {path}")
        print("\n".join(block))
    for what, n in foreign.most_common():
        print(f"third-party (not instrumented, ignored): {n} x {what}")
    print(f"triage: {len(ours)} report(s) in our code, {sum(foreign.values())} in third-party code only")
    return 1 if ours else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
