#!/usr/bin/python3
"""What the per-dataset checksums cost in file size (src/h5/h5file.cpp, docs/run-file.md "Damaged files").

    /usr/bin/python3 bench/h5_checksum_cost.py RUN.h5

Rewrites every dataset of RUN.h5 (any run, checkpoint or profile file) into temporary files in three layouts
and prints their sizes:
  1.8 format, no checksum on datasets under 4096 values (contiguous; the files before 2026-12-24)
  1.8 format, every non-empty dataset chunked with its Fletcher-32 checksum (what dem writes)
  1.10 format, the same checksums (its single-chunk index; not used: a 1.10 file killed while open for
      writing cannot be reopened without h5clear -s)
Datasets of 4096 values or more are deflate-compressed (level 1) in each, with the chunks of RUN.h5. Attributes
are not copied: they are the same in every layout. The sizes depend on the file only, not on the machine.
"""
import argparse
import os
import tempfile

import h5py


def rewrite(source, target, libver, checksum_small):
    with h5py.File(source, "r") as src, h5py.File(target, "w", libver=libver) as dst:
        def copy(name, obj):
            if not isinstance(obj, h5py.Dataset):
                dst.require_group(name)
                return
            options = {}
            if obj.size >= 4096:
                options = dict(chunks=obj.chunks, compression="gzip", compression_opts=1, fletcher32=True)
            elif obj.size > 0 and checksum_small:
                options = dict(chunks=obj.shape, fletcher32=True)
            dst.create_dataset(name, data=obj[()], **options)
        src.visititems(copy)
    return os.path.getsize(target)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", metavar="RUN.h5", help="an HDF5 file written by dem")
    args = parser.parse_args()
    sizes = []
    with h5py.File(args.run, "r") as f:
        f.visititems(lambda name, obj: sizes.append(obj.size) if isinstance(obj, h5py.Dataset) else None)
    counts = {"small": sum(1 for n in sizes if n < 4096), "large": sum(1 for n in sizes if n >= 4096)}
    print(f"{args.run}: {counts['small']} datasets under 4096 values, {counts['large']} at or above "
          f"(HDF5 {h5py.version.hdf5_version})")
    with tempfile.TemporaryDirectory() as tmp:
        plain = rewrite(args.run, os.path.join(tmp, "a.h5"), ("v108", "latest"), False)
        checked = rewrite(args.run, os.path.join(tmp, "b.h5"), ("v108", "latest"), True)
        v110 = rewrite(args.run, os.path.join(tmp, "c.h5"), ("v110", "latest"), True)
    per = (checked - plain) / max(1, counts["small"])
    print(f"1.8, small datasets without checksum : {plain / 1e6:.3f} MB")
    print(f"1.8, every dataset with checksum     : {checked / 1e6:.3f} MB  ({checked / plain:.3f}x; "
          f"{per / 1e3:.2f} kB per small dataset)")
    print(f"1.10, every dataset with checksum    : {v110 / 1e6:.3f} MB  ({v110 / plain:.3f}x)")


if __name__ == "__main__":
    main()
