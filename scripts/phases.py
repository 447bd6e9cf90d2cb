"""Gives each sample of a batch-evaluator profile to a phase of the robot-step.

    perf script -F ip,sym,symoff,dso --no-demangle | python3 scripts/phases.py BINARY src/sim/batch/kernel.rs PATH

Reads `perf script -F ip,sym,symoff,dso --no-demangle`'s samples, keeps those in BINARY
(the sim bench) at their addresses in the file (the symbol's address from `nm` plus the
offset: BINARY is position-independent), and resolves all of them in one `addr2line -i`
call into their inline chains (innermost first). A sample's phase is:

- trig, where any frame of its chain is `sin_cos_lanes` (the two sin/cos of a step);
- gait-noise draws, where its innermost frame is in src/sim/rng.rs;
- otherwise the phase of its innermost frame in src/sim/batch/kernel.rs (`Lanes::step` and
  the steps it calls), by the comment that opens each phase there (the near-block filter,
  the feelers, the light sensors, decide, move, the collisions and slides: the same split as
  the callgrind table in the README); a phase runs from its comment to the next phase's in
  the file, the last to the file's end;
- the step loop, refills and trial setup for the rest of the batch evaluator (src/sim/batch.rs
  and src/sim/batch/: fill, drive_lanes, the feed).

Samples with no frame in the batch evaluator (the bench's set-up: evolving the population,
the GA's breeding, the kernel) are counted apart and left out of the shares.

Prints each phase's share of the samples. Written for the README's per-phase table; the
phases are found from the comments, so moving code keeps the split right.
"""

import collections
import re
import subprocess
import sys

PHASES = [
    ("The blocks within reach of this step", "near-block filter"),
    ("The feelers (Rig::geometric", "feelers (segments, walls, against blocks)"),
    ("The light cones (Rig::light_detects)", "light sensors"),
    ("Decide (Rig::decide)", "decide (rule, gait lookup)"),
    ("Move (World::step_from)", "move (gait, noise, pose, goal)"),
    ("The block collisions and the slides", "collisions and slides"),
]
LOOP = "step loop, refills, trial setup"
TRIG = "trig (two sin/cos)"
DRAWS = "gait-noise draws"
ORDER = [
    "feelers (segments, walls, against blocks)",
    "collisions and slides",
    "near-block filter",
    "light sensors",
    TRIG,
    "move (gait, noise, pose, goal)",
    "decide (rule, gait lookup)",
    DRAWS,
    LOOP,
]


def phase_ranges(kernel_rs):
    """(first line, phase) of each phase in the kernel file, in line order, and the line
    after the file's last."""
    lines = open(kernel_rs).read().split("\n")
    starts = []
    for anchor, name in PHASES:
        at = next((i + 1 for i, l in enumerate(lines) if anchor in l), None)
        if at is None:
            sys.exit(f"phases.py: {kernel_rs}: no line holds {anchor!r}: update PHASES")
        starts.append((at, name))
    starts.sort()
    starts.append((len(lines) + 1, None))
    return starts


def source(loc):
    """The file of an addr2line location `FILE:LINE`."""
    return loc.rsplit(":", 1)[0]


def in_batch(loc):
    """Whether a location is in the batch evaluator (src/sim/batch.rs or src/sim/batch/)."""
    f = source(loc)
    return f.endswith("src/sim/batch.rs") or "src/sim/batch/" in f


def phase_of_line(starts, line):
    for (a, name), (b, _) in zip(starts, starts[1:]):
        if a <= line < b:
            return name
    return None


def symbols(binary):
    """Each symbol's address in `binary` (mangled names, as `perf script --no-demangle`)."""
    out = subprocess.run(["nm", binary], capture_output=True, text=True).stdout
    table = {}
    for l in out.split("\n"):
        f = l.split()
        if len(f) == 3:
            table[f[2]] = int(f[0], 16)
    return table


def main():
    binary, kernel_rs, path = sys.argv[1], sys.argv[2], sys.argv[3]
    starts = phase_ranges(kernel_rs)
    syms = symbols(binary)
    counts = collections.Counter()
    total = 0
    # `ip sym+0xoff (dso)`: the binary is position-independent, so a sample's address in
    # the file is its symbol's (nm) plus its offset, whatever the run's load address was.
    pat = re.compile(r"^\s*[0-9a-f]+\s+(\S+)\+0x([0-9a-f]+)\s+\((.*)\)\s*$")
    name = binary.split("/")[-1]
    for l in sys.stdin:
        if not l.strip():
            continue
        total += 1
        m = pat.match(l)
        if m and m.group(3).endswith(name) and m.group(1) in syms:
            counts[syms[m.group(1)] + int(m.group(2), 16)] += 1
        else:
            counts[None] += 1
    if total == 0:
        sys.exit("phases.py: no samples read")
    addrs = [a for a in counts if a is not None]
    res = subprocess.run(
        ["addr2line", "-i", "-f", "-a", "-e", binary],
        input="\n".join(f"{a:x}" for a in addrs),
        capture_output=True,
        text=True,
    ).stdout.split("\n")
    chains = {}
    cur, chain = None, []
    i = 0
    while i < len(res):
        l = res[i]
        if l.startswith("0x"):
            if cur is not None:
                chains[cur] = chain
            cur, chain = int(l, 16), []
            i += 1
            continue
        if i + 1 < len(res) and l:
            chain.append((l, res[i + 1]))
            i += 2
        else:
            i += 1
    if cur is not None:
        chains[cur] = chain
    phases = collections.Counter()
    outside = 0
    for a, n in counts.items():
        chain = chains.get(a, []) if a is not None else []
        if not any(in_batch(loc) for _, loc in chain):
            outside += n  # not the batch evaluator (the bench's set-up: the GA, the kernel)
            continue
        name = None
        if any("sin_cos_lanes" in f for f, _ in chain):
            name = TRIG
        elif "src/sim/rng.rs" in chain[0][1]:
            name = DRAWS
        else:
            for f, loc in chain:
                if source(loc).endswith(kernel_rs):
                    try:
                        line = int(re.sub(r"\D.*$", "", loc.rsplit(":", 1)[1]))
                    except ValueError:
                        continue
                    name = phase_of_line(starts, line)
                    if name:
                        break
        phases[name or LOOP] += n
    total = sum(phases.values())
    if total == 0:
        sys.exit("phases.py: no sample in the batch evaluator (no line tables?)")
    print(
        f"{path}: {total} samples in the batch evaluator (perf record -e cpu-clock; "
        f"{outside} outside it, left out), share per phase"
    )
    for p in ORDER:
        print(f"  {p:45s} {100.0 * phases[p] / total:5.1f}%")


if __name__ == "__main__":
    main()
