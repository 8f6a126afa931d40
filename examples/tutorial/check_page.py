#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Runs one tutorial program and holds the pages to it (docs/tutorial.md, README.md).

  check_page.py --program BUILD/tutorial_step2_minimum_time --source step2_minimum_time.cpp
                --step step2_minimum_time --page docs/tutorial.md --page README.md

Fails (exit 1, naming what differs) when the program exits non-zero (its own checks failed),
when the block marked `<!-- output: STEP -->` in the pages is not exactly what it printed, or
when a line of a block marked `<!-- code: STEP -->` is not a line of the source, in order
(a line `// ...` or `...` stands for lines left out).
"""
import argparse
import re
import subprocess
import sys


def marked_blocks(text, kind, step):
    pattern = re.compile(r"<!-- %s: %s -->\s*\n```[a-z]*\n(.*?)\n```" % (kind, re.escape(step)),
                         re.S)
    return pattern.findall(text)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--program", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--step", required=True)
    parser.add_argument("--page", action="append", required=True)
    args = parser.parse_args()

    run = subprocess.run([args.program], capture_output=True, text=True, timeout=600)
    sys.stdout.write(run.stdout)
    sys.stderr.write(run.stderr)
    if run.returncode != 0:
        print(f"{args.step}: the program exited {run.returncode} (expected 0: its checks failed)")
        return 1

    pages = {page: open(page, encoding="utf-8").read() for page in args.page}
    outputs = [(page, block) for page, text in pages.items()
               for block in marked_blocks(text, "output", args.step)]
    if len(outputs) != 1:
        print(f"{args.step}: {len(outputs)} blocks marked <!-- output: {args.step} --> in "
              f"{', '.join(args.page)} (expected exactly one)")
        return 1
    output_page, expected = outputs[0]
    printed = [line.rstrip() for line in run.stdout.rstrip("\n").split("\n")]
    shown = [line.rstrip() for line in expected.split("\n")]
    if printed != shown:
        for i in range(max(len(printed), len(shown))):
            got = printed[i] if i < len(printed) else "<no line>"
            want = shown[i] if i < len(shown) else "<no line>"
            if got != want:
                print(f"{args.step}: output line {i + 1} differs from {output_page}:\n"
                      f"  printed: {got}\n  page:    {want}")
                break
        return 1

    source = [line.strip() for line in open(args.source, encoding="utf-8")]
    code_blocks = 0
    for page, text in pages.items():
        for block in marked_blocks(text, "code", args.step):
            code_blocks += 1
            at = 0
            for line in block.split("\n"):
                wanted = line.strip()
                if wanted in ("", "...", "// ..."):
                    continue
                try:
                    at = source.index(wanted, at) + 1
                except ValueError:
                    print(f"{args.step}: {page} shows the line\n  {wanted}\nwhich is not a line "
                          f"of {args.source} (after the block's earlier lines)")
                    return 1
    print(f"{args.step}: exit 0, output as in {output_page}, {code_blocks} code block(s) from the source")
    return 0


if __name__ == "__main__":
    sys.exit(main())
