"""Append the outputs of a continued shear run to those of its first part.

  join_parts.py OUTDIR

A run of in.shear continued with -var resume 1 writes its outputs to files named by the
step S it started from (series.<S>.dat, profile.<S>.dat, scene.<S>.dump).  Each part,
in the order of S, replaces what series.dat, profile.dat and scene.dump hold after S:
the records of steps up to S are kept, those after S are dropped (the stopped run went
on past its last checkpoint; the continued run redid those steps) and the part's records
after S are appended (a continued run writes again the record of step S, which the file
already has).  Then the part is removed.  Text formats of LAMMPS: fix ave/time rows, fix ave/chunk
blocks, dump custom frames.
"""
import glob
import os
import re
import sys


def series_records(lines):
    """fix ave/time: comment lines, then one row per step (step first)."""
    head = [l for l in lines if l.startswith("#")]
    recs = [(int(float(l.split()[0])), [l]) for l in lines if l.strip() and not l.startswith("#")]
    return head, recs


def chunk_records(lines):
    """fix ave/chunk: comment lines, then blocks 'step nchunks total' + nchunks rows."""
    head = [l for l in lines if l.startswith("#")]
    body = [l for l in lines if l.strip() and not l.startswith("#")]
    recs, k = [], 0
    while k < len(body):
        w = body[k].split()
        n = int(w[1])
        recs.append((int(w[0]), body[k:k + 1 + n]))
        k += 1 + n
    return head, recs


def dump_records(lines):
    """dump custom: frames opened by 'ITEM: TIMESTEP' and the step on the next line."""
    recs = []
    starts = [i for i, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]
    for a, b in zip(starts, starts[1:] + [len(lines)]):
        recs.append((int(lines[a + 1]), lines[a:b]))
    return [], recs


KINDS = (("series", ".dat", series_records), ("profile", ".dat", chunk_records),
         ("scene", ".dump", dump_records))


def join(outdir):
    """Join every part in OUTDIR; returns {base file: (records dropped, records added)}."""
    done = {}
    for stem, ext, reader in KINDS:
        base = os.path.join(outdir, stem + ext)
        pat = re.compile(re.escape(stem) + r"\.(\d+)" + re.escape(ext) + "$")
        parts = sorted((int(m.group(1)), p) for p in glob.glob(os.path.join(outdir, f"{stem}.*{ext}"))
                       for m in [pat.search(os.path.basename(p))] if m)
        if not parts:
            continue
        if not os.path.isfile(base):
            sys.exit(f"join_parts: {base} is missing, but parts of it are there")
        with open(base) as f:
            head, recs = reader(f.read().splitlines())
        dropped = added = 0
        for start, p in parts:
            with open(p) as f:
                _, new = reader(f.read().splitlines())
            keep = [r for r in recs if r[0] <= start]
            dropped += len(recs) - len(keep)
            more = [r for r in new if r[0] > start]
            added += len(more)
            recs = keep + more
        tmp = base + ".joining"
        with open(tmp, "w") as out:
            for line in head:
                out.write(line + "\n")
            for _, lines in recs:
                out.write("\n".join(lines) + "\n")
        os.replace(tmp, base)
        for _, p in parts:
            os.remove(p)
        done[base] = (dropped, added)
    return done


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        sys.exit(__doc__.strip().splitlines()[2].strip())
    for base, (dropped, added) in join(argv[0]).items():
        print(f"join_parts: {base}: {dropped} records after the restart step replaced by {added}")


if __name__ == "__main__":
    main()
