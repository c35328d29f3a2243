#!/bin/bash
# A small study on a two-node Ray cluster started on this machine, then the same study in the
# process pool; the result files of the two must be identical (sha256 of every file but
# timings.log, the only one with wall-clock figures). About 2 minutes on 2 cores.
#   examples/ray_two_node_study.sh [work-folder]     (run from the repository root)
# On a real cluster: `ray start --head --port 6390` on one machine, `ray start --address
# HEAD:6390` on each other one, then `taskalloc study --ray HEAD:6390 ...` from any of them
# (see the README, Studies).
set -eu
work=${1:-$(mktemp -d /tmp/taskalloc-ray-study-XXXX)}
bin=$(dirname "$(command -v taskalloc || echo .venv/bin/taskalloc)")
mkdir -p "$work"
cat > "$work/study.yaml" <<'YAML'
evolution: {generations: 6, groups_clonal: 6, groups_single: 6, groups_multi: 6, truncation: 3,
            archive_best_groups: 2, archive_last_generations: 3, checkpoint_every: 2}
evaluation: {sequences: [ABA, BAB]}
study: {conditions: [clonal, single], seeds: [1, 2]}
YAML
trap '"$bin/ray" stop --force >/dev/null 2>&1 || true' EXIT
"$bin/ray" start --head --port 6390 --num-cpus 1 --resources '{"node_head": 1}' \
    --include-dashboard false --temp-dir "$work/ray-head" >/dev/null
"$bin/ray" start --address 127.0.0.1:6390 --num-cpus 1 --resources '{"node_second": 1}' >/dev/null
"$bin/python" -c "import ray; ray.init(address='127.0.0.1:6390', log_to_driver=False); \
print('ray nodes:', sorted(k for n in ray.nodes() if n['Alive'] for k in n['Resources'] \
if k.startswith('node_')))"
"$bin/taskalloc" study --config "$work/study.yaml" --out "$work/ray" --ray 127.0.0.1:6390 \
    --no-progress
"$bin/ray" stop --force >/dev/null
"$bin/taskalloc" study --config "$work/study.yaml" --out "$work/pool" --workers 2 --no-progress
for study in ray pool; do
    (cd "$work/$study" && find . -type f ! -name timings.log ! -name '.*' | sort \
        | xargs sha256sum) > "$work/$study.sha256"
done
if diff "$work/ray.sha256" "$work/pool.sha256" >/dev/null; then
    echo "identical: $(wc -l < "$work/ray.sha256") result files (sha256), Ray and process pool"
else
    echo "DIFFERENT result files:"; diff "$work/ray.sha256" "$work/pool.sha256"; exit 1
fi
