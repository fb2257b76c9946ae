"""Race of runs for one store's run lock: never two holders at once.

Run: python benchmarks/lock_race.py [--trials 500] [--contenders 3] [--hold 0.002]

Each trial leaves the lock file of a run that died without releasing it (a
dead process's record, an empty file, garbage, or none: the kinds rotate),
then starts ``--contenders`` processes at the same moment, each taking the
lock with `drivetrain_mbs.studies.lock.run_lock` (the harness is
tests/race_tools.py). Printed: trials, how many had overlapping holders
(must be 0), how many had no holder at all (must be 0: a stale lock must
never block), the refusal messages seen, and the time per trial.
Issue 16 item 2 reproduced 7 overlapping trials in 60 with the former
delete-and-recreate takeover.
"""

import argparse
import collections
import re
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from race_tools import STALE, trial  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=500)
    parser.add_argument("--contenders", type=int, default=3)
    parser.add_argument("--hold", type=float, default=0.002)
    args = parser.parse_args()
    overlapping, unheld, left, refusals = 0, 0, 0, collections.Counter()
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.trials):
            r = trial(Path(tmp) / str(i), STALE[i % len(STALE)], args.contenders, args.hold)
            overlapping += r["overlaps"] > 0
            unheld += r["holders"] == 0
            left += r["left"]
            refusals.update(re.sub(r"process \d+", "process N", m.split("(")[1].split(",")[0])
                            for m in r["refusals"])
    seconds = time.perf_counter() - t0
    print(f"{args.trials} trials x {args.contenders} contenders: {overlapping} with two holders "
          f"at once, {unheld} with no holder, {left} leaving a lock file; "
          f"{1e3 * seconds / args.trials:.1f} ms per trial")
    for who, n in refusals.most_common():
        print(f"  refused {n}x: another run ({who}, ...)")
    return 1 if overlapping or unheld or left else 0


if __name__ == "__main__":
    sys.exit(main())
