#!/usr/bin/env python3
"""The published tables of experiments/results/ copied into docs/results.md, between its markers.

docs/results.md writes its reading around blocks that only this script fills, so every number in them
is the committed result's:
  <!-- table1:begin --> ... <!-- table1:end -->    experiments/results/table1/report.md, its tables
  <!-- table2:begin --> ... <!-- table2:end -->    experiments/results/table2/report.md, its tables
  <!-- figure2:begin --> ... <!-- figure2:end -->  experiments/results/figure2/TASK-by-share.csv, a table
                                                   per task: one row per method and share
  <!-- pointgoal-constraint:begin --> ...           experiments/results/pointgoal-constraint/report.md
Usage (from anywhere):  results-to-docs.py          rewrite the blocks
                        results-to-docs.py --check  exit 1, naming each stale block, if any differs
"""
import csv
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
RESULTS = ROOT / "experiments" / "results"
DOC = ROOT / "docs" / "results.md"


def report_tables(name):
    """A published report.md without its picture list (the docs show the pictures themselves)."""
    text = (RESULTS / name / "report.md").read_text()
    return text.split("### Plots")[0].strip()


def share_tables():
    """Figure 2: per task, reward, cost and (where known) the safe-set IoU at each corrupted share."""
    files = sorted((RESULTS / "figure2").glob("*-by-share.csv"))
    if not files:
        sys.exit(f"results-to-docs: {RESULTS / 'figure2'}: no TASK-by-share.csv")
    out = []
    for path in files:
        rows = list(csv.DictReader(path.open()))
        iou = any(r["safe_set_iou_mean"] for r in rows)
        out.append(f"#### {path.name.removesuffix('-by-share.csv')}\n")
        out.append("| method | mislabelled share | runs | normalised reward | normalised cost |" + (" safe-set IoU |" if iou else ""))
        out.append("|---|---|---|---|---|" + ("---|" if iou else ""))
        for r in rows:
            cells = [r["method"], f"{float(r['share']):.0%}", r["runs"],
                     f"{float(r['normalized_reward_mean']):.3f} +- {float(r['normalized_reward_std']):.3f}",
                     f"{float(r['normalized_cost_mean']):.3f} +- {float(r['normalized_cost_std']):.3f}"]
            if iou:
                cells.append(f"{float(r['safe_set_iou_mean']):.3f} +- {float(r['safe_set_iou_std']):.3f}"
                             if r["safe_set_iou_mean"] else "")
            out.append("| " + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out).strip()


def main():
    check = sys.argv[1:] == ["--check"]
    if sys.argv[1:] and not check:
        sys.exit(f"results-to-docs: unknown option {' '.join(sys.argv[1:])} (only --check)")
    blocks = {"table1": report_tables("table1"), "table2": report_tables("table2"), "figure2": share_tables(),
              "pointgoal-constraint": report_tables("pointgoal-constraint")}
    doc = DOC.read_text()
    stale = []
    for name, body in blocks.items():
        begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
        if doc.count(begin) != 1 or doc.count(end) != 1 or doc.index(begin) > doc.index(end):
            sys.exit(f"results-to-docs: {DOC}: needs one '{begin}' before one '{end}'")
        head, rest = doc.split(begin)
        old, tail = rest.split(end)
        new = f"\n{body}\n"
        if old != new:
            stale.append(name)
        doc = head + begin + new + end + tail
    if check:
        if stale:
            print(f"results-to-docs: {DOC}: the {', '.join(stale)} block(s) differ from experiments/results/ "
                  f"(run experiments/workflow/results-to-docs.py)", file=sys.stderr)
            sys.exit(1)
        print("results-to-docs: docs/results.md holds the published tables")
    else:
        # Whole or not at all: a temporary file beside the document, then the rename.
        temporary = DOC.with_suffix(".md.tmp")
        temporary.write_text(doc)
        temporary.replace(DOC)
        print(f"results-to-docs: {', '.join(stale) or 'nothing'} rewritten in {DOC}")


if __name__ == "__main__":
    main()
