#!/usr/bin/env python3
"""test_figures.py: every benchmark figure that README.md and docs/*.md quote comes from the
recorded benchmark output, docs/bench.md, so that pages cannot drift apart.

A quoted figure is a number (at least three digits, or with a decimal point) on a line, or in
a paragraph or table whose first line, names its source: `make bench`, `make soak`, `make pil`, `make firmware`,
`snake-busload`, a benchmark program (bench_*), or docs/bench.md; and every number in the
figure column of README's "Speed and size" table.
Text in backticks (commands, options) is not a figure.  A figure matches when some number in
docs/bench.md, in the same unit or scaled by 1e3 or 1e6 either way, rounds to it at the
figure's precision.  Exit 0 when all match, 1 listing the ones that do not.
"""
import decimal
import glob
import os
import re
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
os.chdir(ROOT)
SEP = "[ \u2009\u202f\u00a0]"
NUM = re.compile(r"(?<![\w.#/-])(\d{1,3}(?:" + SEP + r"\d{3})+(?:\.\d+)?|\d+\.\d+|\d{3,})(?![\w/-]|\.\d)")
SOURCE = re.compile(r"make (bench|soak|pil|firmware)\b|\bbench_[a-z_]+|bench\.md|snake-busload")


def numbers(text):
    text = re.sub(r"`[^`]*`", " ", text)           # commands and options
    text = re.sub(r"\]\([^)]*\)", "]", text)        # link targets
    text = re.sub(r"\b(19|20)\d\d-\d\d-\d\d\b", " ", text)  # dates
    return [re.sub(SEP, "", m) for m in NUM.findall(text)]


bench = open("docs/bench.md", encoding="utf-8").read()
values = set()
for tok in numbers(bench.replace("`", " ")) + re.findall(r"\d+(?:\.\d+)?", bench):
    values.add(float(tok))
SCALES = (1.0, 1e3, 1e-3, 1e6, 1e-6)


def matches(fig):
    q = decimal.Decimal(fig)
    exp = q.as_tuple().exponent
    for b in values:
        for s in SCALES:
            v = decimal.Decimal(repr(b * s)).quantize(decimal.Decimal(1).scaleb(exp),
                                                         rounding=decimal.ROUND_HALF_UP)
            if v == q:
                return True
    return False


bad, checked = [], 0
pages = ["README.md"] + sorted(p for p in glob.glob("docs/*.md")
                              if not p.endswith(("bench.md", "misra.md")))  # misra: rule numbers
for page in pages:
    lines = open(page, encoding="utf-8").read().split("\n")
    # paragraphs: runs of non-blank lines; a paragraph naming a source quotes figures
    para_of, para_src, k, first = [], {}, 0, True
    for line in lines:
        if not line.strip():
            k += 1
            first = True
        elif first:
            first = False
            if SOURCE.search(re.sub(r"`([^`]*)`", r"\1", line)):
                para_src[k] = True
        para_of.append(k)
    in_speed_table = False
    for n, line in enumerate(lines, 1):
        if line.startswith("```"):
            continue
        if page == "README.md" and line.startswith("#"):
            in_speed_table = line.strip().lower() == "### speed and size"
        figures = []
        if in_speed_table and line.startswith("|") and not line.startswith("|---"):
            cells = line.split("|")
            figures = numbers(cells[2]) if len(cells) > 3 else []
        elif (para_src.get(para_of[n - 1]) or SOURCE.search(re.sub(r"`([^`]*)`", r"\1", line))) \
                and not line.startswith("#"):
            figures = numbers(line)
        for fig in figures:
            if re.fullmatch(r"(19|20)\d\d", fig):   # a year
                continue
            checked += 1
            if not matches(fig):
                bad.append(f"{page}:{n}: {fig} is not in docs/bench.md")
print(f"test_figures: {checked} quoted figures in {len(pages)} pages checked against docs/bench.md")
for b in bad:
    print("FAIL: " + b)
sys.exit(1 if bad else 0)
