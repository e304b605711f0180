#!/usr/bin/env bash
# `make docs`, its figures: the pictures README.md and docs/ show are committed copies in
# docs/figures/; this refreshes each from where the benchmark that draws it writes it (`make bench`
# never writes under docs/, so a clone stays clean and its builds are not stamped -dirty):
#   fig1..fig6, sfo_u_field.mp4   bench/out/paper/figures/       (make bench)
#   fig7_ampc_study.png           bench/out/ampc_study/figures/  (make bench-ampc-study)
#   robustness_paper.png          bench/out/robustness_paper/robustness.png (make bench-robustness)
#   fig8_ampc_design.png          bench/out/ampc_design/figures/ (make bench-ampc-design)
#   estimation_study.png          bench/out/estimation_study/figures/ (make bench-estimation)
# A figure that was not made there is kept as committed, and named. Each copy is written beside
# its target and renamed (a half copy never replaces a good figure).
#   bash scripts/copy_doc_figures.sh [REPO_ROOT]
set -euo pipefail
root=${1:-.}
dest="$root/docs/figures"
copied=0 kept=0
for target in "$dest"/*; do
  name=$(basename "$target")
  case "$name" in
    fig7_ampc_study.png) src="$root/bench/out/ampc_study/figures/$name" ;;
    robustness_paper.png) src="$root/bench/out/robustness_paper/robustness.png" ;;
    fig8_ampc_design.png) src="$root/bench/out/ampc_design/figures/$name" ;;
    estimation_study.png) src="$root/bench/out/estimation_study/figures/$name" ;;
    *) src="$root/bench/out/paper/figures/$name" ;;
  esac
  if [ -f "$src" ]; then
    cp "$src" "$dest/.$name.tmp.$$"
    mv -f "$dest/.$name.tmp.$$" "$target"
    echo "docs/figures/$name <- ${src#"$root"/}"
    copied=$((copied + 1))
  else
    echo "docs/figures/$name kept as committed (no ${src#"$root"/})"
    kept=$((kept + 1))
  fi
done
echo "== docs/figures: $copied refreshed, $kept kept =="
