#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Makes tests/visuals/run/ from a real pipeline run, with 7 significant digits (small enough to
commit). The fixture in the repository was made with

  build/examples/baleka/baleka pipeline --speed 1.5 --no-search --seeds 0 --nodes 20 \
      --accel-nodes 20 --decel-nodes 20 --cycles 1 --out /tmp/small --no-plots --no-animation
  /usr/bin/python3 tests/visuals/make_fixture.py /tmp/small tests/visuals/run
"""
import os
import shutil
import sys

KEEP = ["acceleration.csv", "gait.csv", "deceleration.csv", "stitched.csv", "summary.json",
        "model.json"]


def shorten(field):
    try:
        return f"{float(field):.7g}"
    except ValueError:
        return field


def main(src, dst):
    os.makedirs(dst, exist_ok=True)
    for name in KEEP:
        if name.endswith(".csv"):
            with open(os.path.join(src, name)) as f:
                lines = f.read().splitlines()
            with open(os.path.join(dst, name), "w") as f:
                f.write(lines[0] + "\n")
                for line in lines[1:]:
                    f.write(",".join(shorten(x) for x in line.split(",")) + "\n")
        else:
            shutil.copy(os.path.join(src, name), os.path.join(dst, name))


if __name__ == "__main__":
    main(*sys.argv[1:3])
