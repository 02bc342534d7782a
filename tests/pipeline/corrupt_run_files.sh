#!/usr/bin/env bash
# Run files that are truncated, corrupted or of another schema: dem profile and janssen-fit exit 1 with a
# message naming the file, and neither takes such a file for a finished run.
set -uo pipefail
cd "$SOURCE_DIR"
dir="$WORK_DIR/corrupt"
rm -rf "$dir" && mkdir -p "$dir"
dem="$BUILD_DIR/src/app/dem"
fit="$BUILD_DIR/src/fit/janssen-fit"
"$dem" run scenes/demo-silo.yaml --out "$dir/good.h5" --threads 1 --quiet --set container.diameter=0.012 \
  --set feeding.particles=300 --set feeding.batches=5 || exit 1
size=$(stat -c %s "$dir/good.h5")
head -c $((size / 2)) "$dir/good.h5" > "$dir/truncated.h5"
cp "$dir/good.h5" "$dir/superblock.h5"
printf 'garbage!garbage!' | dd of="$dir/superblock.h5" bs=1 seek=0 conv=notrunc status=none
cp "$dir/good.h5" "$dir/schema.h5"
/usr/bin/python3 -c 'import h5py, sys; h5py.File(sys.argv[1], "r+").attrs["schema_version"] = 2' "$dir/schema.h5"
fail=0
for bad in truncated superblock schema; do
  for prog in profile fit; do
    if [ $prog = profile ]; then
      out=$("$dem" profile "$dir/$bad.h5" --out "$dir/p-$bad.h5" 2>&1); rc=$?
    else
      out=$("$fit" case --name c --out "$dir/fit-$bad" "$dir/$bad.h5" 2>&1); rc=$?
    fi
    if [ $rc -ne 1 ] || ! grep -q "$dir/$bad.h5" <<<"$out"; then
      echo "$prog on the $bad file: exit $rc, expected 1 with the file named: $out"; fail=1
    fi
  done
done
"$dem" profile "$dir/good.h5" --out "$dir/p-good.h5" -q || { echo "the intact file was refused"; fail=1; }
[ $fail -eq 0 ] && echo "corrupted run files: refused by dem profile and janssen-fit with the file named"
exit $fail
