#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Helpers of tools/hostile-inputs.sh (issue 15's sweep of bad and hostile inputs):
#   sweep PROGRAM HELP_FILE BASE_ARGS   the systematic cases of one program, from its --help table
#   ckpt IN OUT [--raw] EDIT...         a corrupted copy of a checkpoint (io/archive.hpp's layout)
#   stl DIR KIND...                     hostile STL files, DIR/KIND.stl
#   noise N SEED OUT                    N bytes that look random, the same for the same SEED
#   records DIR                         what is wrong with a run's records (NaN, blow-up, a hole), or nothing
#   summary CASES_TSV                   the markdown tables, one per class, of the cases' outcomes
# Python rather than shell: the sweep reads a table, the checkpoint edits are binary, and the
# summary counts; the shell script stays the list of cases and their classification.
import math
import os
import random
import re
import struct
import sys

# ---------------------------------------------------------------- sweep


def parse_help(text):
    """(key, type, unit, allowed) for each row of a program's --help table."""
    rows = []
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("parameter "))
    for line in lines[start + 1:]:
        cols = re.split(r"\s{2,}", line.strip())
        if len(cols) < 5:
            continue
        key, typ, unit, _default, allowed = cols[:5]
        rows.append((key, typ, unit, allowed))
    return rows


def parse_range(allowed):
    """(lo, lo_closed, hi, hi_closed) of "(0, 10] m", "[0, inf)", or None (no range)."""
    m = re.match(r"([\[(])([^,]+), ([^\])]+)([\])])", allowed)
    if not m:
        return None
    lo, hi = float(m.group(2)), float(m.group(3))
    return lo, m.group(1) == "[", hi, m.group(4) == "]"


def outside(bound, closed, side, integer):
    """The value just outside a bound: the bound itself where it is open, else the next value
    past it (the next integer, or the next double)."""
    if not closed:
        return str(int(bound)) if integer else repr(bound)
    if integer:
        return str(int(bound) - 1 if side == "lo" else int(bound) + 1)
    return repr(math.nextafter(bound, -math.inf if side == "lo" else math.inf))


def near_key(key, keys):
    """An unknown key one edit from a real one and no real key itself: the last letter dropped,
    else doubled, else the last two swapped."""
    for cand in (key[:-1], key + key[-1], key[:-2] + key[-1] + key[-2]):
        if cand not in keys and cand:
            return cand
    return key + "x"


# The label prefix of each program's cases, by the variable that holds its path in the script.
SHORT = {"CONE": "cone", "SHIP": "ship", "SBROKEN": "ship_broken", "BCONE": "broken_cone"}


def sweep(program, help_file, base):
    """Tab-separated case lines (class, label, limit s, expectation, pattern, command) of the
    program whose path is in the script's variable `program`, its cases run with `base`."""
    with open(help_file) as f:
        rows = parse_help(f.read())
    keys = {r[0] for r in rows}
    out = []

    def case(label, pattern, args, config=None):
        if config is not None:
            # The bad value through a config file instead of the command line: the message must
            # name the file and the key.
            cmd = "printf '%s\\n' " + shq(config) + " > $W/bad.cfg; $" + program + " " + base + " --config=$W/bad.cfg"
        else:
            cmd = "$" + program + " " + base + " " + args
        out.append("\t".join(["parameters", SHORT[program] + ":" + label, "30", "refuse", pattern, cmd]))

    for key, typ, unit, allowed in rows:
        pat = re.escape(key)
        integer = typ in ("int", "long", "long long", "size_t", "unsigned", "integer", "unsigned integer")
        numeric = integer or typ in ("double", "float")
        if numeric:
            r = parse_range(allowed)
            if r:
                lo, lo_c, hi, hi_c = r
                if math.isfinite(lo):
                    case(key + "=below", pat, shq(key + "=" + outside(lo, lo_c, "lo", integer)))
                if math.isfinite(hi):
                    case(key + "=above", pat, shq(key + "=" + outside(hi, hi_c, "hi", integer)))
            for v in ("nan", "inf", "-inf"):
                case(key + "=" + v, pat, shq(key + "=" + v))
            case(key + "=empty", pat, shq(key + "="))
            case(key + "=text", pat, shq(key + "=" + ("1.5" if integer else "abc")))
            if unit not in ("-", ""):
                case(key + "=unit", pat, shq(key + "=1 " + unit))
            case(key + "=nan(config)", pat + ".*bad\\.cfg:1", None, config=key + " = nan")
        elif allowed.startswith("one of"):
            choices = re.findall(r"[^{}, ]+", allowed[allowed.index("{"):])
            case(key + "=wrong-case", pat, shq(key + "=" + choices[0].upper()))
            case(key + "=empty", pat, shq(key + "="))
            case(key + "=nan(config)", pat + ".*bad\\.cfg:1", None, config=key + " = nan")
        # Free strings (folders and files) have cases of their own in the script.
        case(key + "=unknown-near", re.escape(near_key(key, keys)) + ".*did you mean", shq(near_key(key, keys) + "=1"))
    print("\n".join(out))


def shq(s):
    """s quoted for bash."""
    return "'" + s.replace("'", "'\\''") + "'"


# ---------------------------------------------------------------- checkpoint edits

MAGIC = 16
HEADER = MAGIC + 4
TRAILER = 16


def fnv1a64(data):
    h = 1469598103934665603
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def records(b):
    """name -> (offset of its name length field, offset of its data, element size, count)."""
    pos, out = HEADER, {}
    while pos + TRAILER < len(b):
        (n,) = struct.unpack_from("<I", b, pos)
        name = bytes(b[pos + 4:pos + 4 + n]).decode()
        size, count = struct.unpack_from("<IQ", b, pos + 4 + n)
        out[name] = (pos, pos + 16 + n, size, count)
        pos += 16 + n + size * count
    return out


def ckpt(args):
    """Applies edits to a copy of a checkpoint. Edits:
    flip:REC:BYTE      xor 0x10 into byte BYTE of record REC's data (REC '@' = the file, negative from its end)
    set:REC:BYTE:FMT:EXPR  write struct FMT at that byte; EXPR may use `old` (the value there), nan, inf
    meta:REC:FIELD:EXPR    the record's namelen, size or count field
    heal               clear the break step of the first broken bond
    pad:N              N zero bytes after the last record
    cut:N              keep the first N bytes (N < 0: drop -N from the end)
    Resealed (the checksum recomputed: an edit by someone who knows the format) unless --raw."""
    src, dst, edits = args[0], args[1], args[2:]
    raw = "--raw" in edits
    edits = [e for e in edits if e != "--raw"]
    with open(src, "rb") as f:
        b = bytearray(f.read())
    cut = None
    for e in edits:
        parts = e.split(":")
        recs = records(b)
        if parts[0] == "flip":
            at = int(parts[2]) if parts[1] == "@" else recs[parts[1]][1] + int(parts[2])
            b[at] ^= 0x10
        elif parts[0] == "set":
            at = int(parts[2]) if parts[1] == "@" else recs[parts[1]][1] + int(parts[2])
            (old,) = struct.unpack_from(parts[3], b, at)
            struct.pack_into(parts[3], b, at, eval(parts[4], {"nan": math.nan, "inf": math.inf, "old": old}))
        elif parts[0] == "meta":
            name_at, _data, _size, _count = recs[parts[1]]
            n = len(parts[1])
            at, fmt = {"namelen": (name_at, "<I"), "size": (name_at + 4 + n, "<I"),
                       "count": (name_at + 8 + n, "<Q")}[parts[2]]
            (old,) = struct.unpack_from(fmt, b, at)
            struct.pack_into(fmt, b, at, eval(parts[3], {"old": old}))
        elif parts[0] == "heal":
            _n, at, size, count = recs["break_step"]
            k = next(k for k in range(count) if struct.unpack_from("<I", b, at + 4 * k)[0] != 0xFFFFFFFF)
            struct.pack_into("<I", b, at + 4 * k, 0xFFFFFFFF)
        elif parts[0] == "pad":
            b[len(b) - TRAILER:len(b) - TRAILER] = b"\0" * int(parts[1])
        elif parts[0] == "cut":
            cut = int(parts[1])
        else:
            sys.exit("unknown edit " + e)
    if not raw and len(b) >= HEADER + TRAILER:
        struct.pack_into("<Q", b, len(b) - 8, fnv1a64(b[:len(b) - TRAILER]))
    if cut is not None:
        b = b[:cut]
    with open(dst, "wb") as f:
        f.write(b)


# ---------------------------------------------------------------- STL files


def box(lo, hi):
    """The 12 outward triangles of an axis-aligned box."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0), (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    faces = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4), (1, 2, 6), (1, 6, 5), (2, 3, 7),
             (2, 7, 6), (3, 0, 4), (3, 4, 7)]
    return [(v[a], v[b], v[c]) for a, b, c in faces]


def ascii_stl(tris, name="hull"):
    out = ["solid " + name]
    for t in tris:
        out.append("  facet normal 0 0 0\n    outer loop")
        out += ["      vertex %r %r %r" % p for p in t]
        out.append("    endloop\n  endfacet")
    out.append("endsolid " + name)
    return "\n".join(out) + "\n"


def noise(n, seed):
    """n bytes that look random and are the same in every run (a sweep must be repeatable)."""
    return random.Random(seed).randbytes(n)


def stl(kind, dst):
    """A hull-sized box (1 m x 0.2 m x 0.3 m, keel at -0.1 m) spoiled as `kind` says."""
    hull = box((-0.5, -0.1, -0.1), (0.5, 0.1, 0.2))
    data = None
    if kind == "good":
        text = ascii_stl(hull)
    elif kind == "huge":  # coordinates of 1e300: their squares overflow
        text = ascii_stl([tuple((x * 1e300, y * 1e300, z * 1e300) for x, y, z in t) for t in hull])
    elif kind == "open":  # one face missing
        text = ascii_stl(hull[:-2])
    elif kind == "inward":  # every triangle wound the other way
        text = ascii_stl([(t[0], t[2], t[1]) for t in hull])
    elif kind == "nan":
        text = ascii_stl(hull).replace("vertex 0.5 ", "vertex nan ", 1)
    elif kind == "millimetres":  # a hull drawn in mm: 1000 m long
        text = ascii_stl([tuple((x * 1e3, y * 1e3, z * 1e3) for x, y, z in t) for t in hull])
    elif kind == "degenerate":  # every vertex in one point
        text = ascii_stl([((0, 0, 0), (0, 0, 0), (0, 0, 0))] * 12)
    elif kind == "empty":
        text = ""
    elif kind == "solid-only":
        text = "solid hull\nendsolid hull\n"
    elif kind == "garbled":  # an ASCII file cut in the middle of a vertex
        t = ascii_stl(hull)
        text = t[:len(t) // 2]
    elif kind == "binary-count":  # a binary header that promises a billion triangles
        data = b"\0" * 80 + struct.pack("<I", 1000000000) + b"\0" * 50
    elif kind == "binary-random":
        data = noise(84 + 50 * 7, 3)
    elif kind == "binary-good":
        data = b"\0" * 80 + struct.pack("<I", len(hull))
        for t in hull:
            data += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *p) for p in t) + b"\0\0"
    else:
        sys.exit("unknown STL kind " + kind)
    with open(dst, "wb") as f:
        f.write(data if data is not None else text.encode())


# ---------------------------------------------------------------- records


def read_csv(path):
    with open(path) as f:
        lines = f.read().splitlines()
    if not lines:
        return [], []
    head = lines[0].split(",")
    return head, [line.split(",") for line in lines[1:] if line]


def check_records(folder):
    """Prints what is wrong with the records of a finished or stopped run: a NaN or inf in a CSV
    record, a kinetic energy beyond 1e4 J (these cases' sheets hold a few kg drifting at 0.5 m/s:
    about 1 J), a time axis with a hole (a step above 1.5 times the median sampling interval)."""
    problems = []
    for name in ("loads.csv", "breaks.csv", "resistance.csv"):
        path = os.path.join(folder, name)
        if not os.path.isfile(path):
            continue
        head, rows = read_csv(path)
        if any(re.fullmatch(r"[-+]?(nan|inf)", c.strip(), re.I) for r in rows for c in r):
            problems.append(name + " holds nan or inf")
        if "kinetic_energy" in head and rows:
            k = head.index("kinetic_energy")
            try:
                peak = max(float(r[k]) for r in rows if len(r) > k)
            except ValueError:
                peak = math.inf
            if peak > 1e4:
                problems.append("%s: kinetic energy %.3g J" % (name, peak))
        if name != "breaks.csv" and head and head[0] == "t" and len(rows) > 2:
            try:
                t = [float(r[0]) for r in rows]
            except ValueError:
                problems.append(name + " holds a row that is no number")
                continue
            steps = sorted(b - a for a, b in zip(t, t[1:]))
            median = steps[len(steps) // 2]
            worst = max(steps)
            if worst > 1.5 * median or steps[0] <= 0:
                problems.append("%s: the time axis has a hole of %.3g s (or goes back)" % (name, worst))
    summary = os.path.join(folder, "summary.txt")
    if os.path.exists(summary) and os.path.getsize(summary) == 0:
        problems.append("summary.txt is empty")
    if problems:
        print("WRONG RESULT: " + "; ".join(problems))


# ---------------------------------------------------------------- summary

OUTCOMES = ["refused clearly", "refused, message not naming it", "crashed", "silently accepted"]


def summary(cases_tsv):
    """Markdown: the counts of each class in one table, then a table per class (its outcomes and
    how they were judged), each followed by its cases that were not plainly refused."""
    with open(cases_tsv) as f:
        rows = [line.rstrip("\n").split("\t") for line in f][1:]
    classes = []
    for r in rows:
        if r[0] not in classes:
            classes.append(r[0])
    print("| class | tried | " + " | ".join(OUTCOMES) + " |")
    print("| --- | ---: |" + " ---: |" * len(OUTCOMES))
    total = [0] * (len(OUTCOMES) + 1)
    for c in classes:
        mine = [r for r in rows if r[0] == c]
        counts = [len(mine)] + [sum(1 for r in mine if r[2] == o) for o in OUTCOMES]
        total = [a + b for a, b in zip(total, counts)]
        print("| " + c + " | " + " | ".join(str(n) for n in counts) + " |")
    print("| **all** | " + " | ".join("**%d**" % n for n in total) + " |")
    for c in classes:
        mine = [r for r in rows if r[0] == c]
        print("\n## " + c + "\n")
        print("| outcome | cases | judged by |")
        print("| --- | ---: | --- |")
        for o in OUTCOMES:
            of = [r for r in mine if r[2] == o]
            # How each was judged, its exit code left out ("handled and said so (exit 1)").
            hows = {}
            for r in of:
                h = re.sub(r" \(exit \d+\)$", "", r[6])
                hows[h] = hows.get(h, 0) + 1
            print("| %s | %d | %s |" % (o, len(of), "; ".join("%s: %d" % (h, n) for h, n in hows.items()) or "-"))
        special = [r for r in mine if not (r[2] == OUTCOMES[0] and r[6] == "refused")]
        if special:
            print("\n| case | outcome | judged by | exit | s | first line of its output |")
            print("| --- | --- | --- | ---: | ---: | --- |")
            for r in special:
                cells = [r[1], r[2], r[6], r[3], r[4], r[5].strip()]
                print("| " + " | ".join(x.replace("|", "\\|") for x in cells) + " |")


def main():
    cmd, args = sys.argv[1], sys.argv[2:]
    if cmd == "sweep":
        sweep(*args)
    elif cmd == "ckpt":
        ckpt(args)
    elif cmd == "noise":
        with open(args[2], "wb") as f:
            f.write(noise(int(args[0]), int(args[1])))
    elif cmd == "stl":
        for kind in args[1:]:
            stl(kind, os.path.join(args[0], kind + ".stl"))
    elif cmd == "records":
        check_records(*args)
    elif cmd == "summary":
        summary(*args)
    else:
        sys.exit("unknown command " + cmd)


if __name__ == "__main__":
    main()
