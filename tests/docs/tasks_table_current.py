#!/usr/bin/env python3
"""docs/tasks.md's table of task facts against `gdcbf tasks --markdown`, which reads them from the task
objects and their registrations: a changed step, length, limit or reference return fails here until
the table is regenerated (the message says how)."""
import difflib
import pathlib
import subprocess
import sys

BEGIN = "<!-- begin: gdcbf tasks --markdown -->"
END = "<!-- end: gdcbf tasks --markdown -->"


def main() -> int:
    gdcbf, docs = sys.argv[1], pathlib.Path(sys.argv[2])
    text = docs.read_text()
    if BEGIN not in text or END not in text:
        print(f"{docs}: the markers {BEGIN} and {END} are missing")
        return 1
    documented = text.split(BEGIN, 1)[1].split(END, 1)[0].strip().splitlines()
    printed = subprocess.run([gdcbf, "tasks", "--markdown"], check=True, capture_output=True, text=True).stdout.strip().splitlines()
    if documented == printed:
        return 0
    print(f"{docs}: the task table differs from `gdcbf tasks --markdown`; paste its output between the markers:")
    sys.stdout.writelines(line + "\n" for line in difflib.unified_diff(documented, printed, "docs/tasks.md", "gdcbf tasks --markdown", lineterm=""))
    return 1


if __name__ == "__main__":
    sys.exit(main())
