#!/bin/sh
# Builds the libFuzzer seed corpora from small point-cloud files (see docs/fuzzing.md):
#   OUT/all  every file with its format selector byte prepended (for fuzz_point_cloud_readers:
#            first byte % 5 = 0 PCD, 1 PLY, 2 KITTI .bin, 3 3DTK .3d, 4 xyz text)
#   OUT/pcd  the .pcd files as they are (for fuzz_pcd)
#   OUT/ply  the .ply files as they are (for fuzz_ply)
# Usage: make_seed_corpus.sh OUT SOURCE_DIR...   (files with other extensions are ignored)
set -eu
[ $# -ge 2 ] || { echo "usage: $0 OUT SOURCE_DIR..." >&2; exit 2; }
out=$1
shift
rm -rf "$out/all" "$out/pcd" "$out/ply"
mkdir -p "$out/all" "$out/pcd" "$out/ply"
for dir in "$@"; do
  for f in "$dir"/*; do
    [ -f "$f" ] || continue
    name=$(basename "$f")
    case "$name" in
      *.pcd) sel='\000'; cp "$f" "$out/pcd/$name" ;;
      *.ply) sel='\001'; cp "$f" "$out/ply/$name" ;;
      *.bin) sel='\002' ;;
      *.3d) sel='\003' ;;
      *.xyz|*.txt|*.csv) sel='\004' ;;
      *) continue ;;
    esac
    # The same name can come from two source folders: keep both.
    target="$out/all/$name"
    [ -e "$target" ] && target="$out/all/$(basename "$dir")_$name"
    { printf "$sel"; cat "$f"; } > "$target"
  done
done
echo "seed corpus in $out: $(ls "$out/all" | wc -l) files (all), $(ls "$out/pcd" | wc -l) (pcd), $(ls "$out/ply" | wc -l) (ply)"
