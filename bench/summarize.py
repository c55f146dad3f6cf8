"""Turns the Markdown that bench/run_bench.sh prints into the README's one-table summary.
usage: summarize.py BENCH_OUTPUT.md"""
import re
import sys

text = open(sys.argv[1]).read()
rows = []
for section in text.split("\n## ")[1:]:
    name = section.split("\n", 1)[0]
    tables = re.findall(r"\| before WCN \|(.*?)\n.*?\| after WCN \|(.*?)\n.*?\n\|---.*?\n\| ([0-9.].*?)\n", section, re.S)
    if not tables:
        continue
    def cols(line):
        return [c.strip() for c in line.strip().strip("|").split("|")]
    before, after, timing = (cols(x) for x in tables[0])
    seed_after = cols(tables[1][1])[6] if len(tables) > 1 else ""
    tg = re.search(r"TetGen -rYO9/7 on the same input: ([0-9.]+) s.*?\n\s+WCN\s+(\S+\s+){6}(\S+)", section, re.S)
    rows.append([name, before[8], before[6], after[6], seed_after, tg.group(3) if tg else "", after[11], after[12],
                 timing[3], timing[4], timing[6], timing[11]])
print("| input | tets in | max WCN in | max WCN default | max WCN seed mode | max WCN tetgen -rO9/7 "
      "| tets with WCN >= 2 after | inverted after | end-to-end s | tets/s | bytes/tet | invariants |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print("| " + " | ".join(r) + " |")
