#!/usr/bin/env bash
# CI for campaigns across processes: builds with -DCOXSWAIN_WITH_MPI=ON (installing OpenMPI from
# Debian if missing), runs one small campaign threaded and under mpirun with 2 and 3 ranks, and a
# resume under mpirun of a campaign cut short; every runs.csv and campaign.json must be identical
# to the threaded one, byte for byte. The same for a small tuning run (`coxswain tune`: evals.csv,
# tune.md, tuned.yaml). About a minute on 2 cores (most of it the build).
#   tools/ci-mpi.sh            build in build-mpi/ (BUILD_DIR=... to change)
set -euo pipefail
case "${1:-}" in
  -h | --help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;;
esac
cd "$(dirname "$0")/.."
BUILD=${BUILD_DIR:-build-mpi}

if ! dpkg -s libopenmpi-dev openmpi-bin >/dev/null 2>&1; then
  echo "ci-mpi: installing OpenMPI"
  SUDO=$([ "$(id -u)" = 0 ] && echo "" || echo sudo)
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends libopenmpi-dev openmpi-bin
fi

cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON -DCOXSWAIN_WITH_MPI=ON \
  -DCOXSWAIN_BUILD_TESTS=OFF -DCOXSWAIN_BUILD_BENCH=OFF >/dev/null
cmake --build "$BUILD" -j"$(nproc)" --target coxswain_cli
COX="$BUILD/coxswain"
MPIRUN=(mpirun --allow-run-as-root --oversubscribe)

WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
# 20 Monte Carlo runs at each of 2 grid points of the paper's straight-line case, 20 s each.
{
  cat scenarios/paper/straight-weak.yaml
  cat <<'YAML'
campaign:
  runs: 20
  seed: 2024
  vary:
    initial_state.y: {uniform: [-10, 10]}
    vessel.deviation.k_r: {normal: [0.1, 0.05]}
  grid:
    controller.type: [aftc, los-pid]
YAML
} >"$WORK/c.yaml"
ARGS=(campaign "$WORK/c.yaml" --set duration=20 --quiet)

same() {  # same DIR: runs.csv and campaign.json of DIR equal the threaded ones
  diff "$WORK/threaded/runs.csv" "$1/runs.csv"
  diff "$WORK/threaded/campaign.json" "$1/campaign.json"
  echo "ci-mpi: $1: identical to the threaded run"
}

"$COX" "${ARGS[@]}" --threads 2 --out "$WORK/threaded" >/dev/null
rows=$(($(wc -l <"$WORK/threaded/runs.csv") - 1))
[ "$rows" = 40 ] || { echo "ci-mpi: expected 40 rows, found $rows" >&2; exit 1; }

"${MPIRUN[@]}" -n 2 "$COX" "${ARGS[@]}" --threads 1 --out "$WORK/mpi2" >/dev/null
same "$WORK/mpi2"
"${MPIRUN[@]}" -n 3 "$COX" "${ARGS[@]}" --threads 1 --out "$WORK/mpi3" >/dev/null
same "$WORK/mpi3"

# Resume under mpirun: keep the header, runs 0-10 and 20-24 (holes), and half a line.
mkdir -p "$WORK/resume"
cp "$WORK/threaded/campaign.lock.json" "$WORK/resume/"
{
  sed -n '1,12p;22,26p' "$WORK/threaded/runs.csv"
  sed -n '27p' "$WORK/threaded/runs.csv" | head -c 40
} >"$WORK/resume/runs.csv"
"${MPIRUN[@]}" -n 2 "$COX" "${ARGS[@]}" --threads 1 --resume --out "$WORK/resume" >/dev/null
same "$WORK/resume"

# Tuning over ranks (docs/tune.md): every rank runs the same optimizer and the candidates' runs
# are spread as a campaign's; 11 candidates x 3 draws of a 20 s straight line, 2 held out.
cat >"$WORK/t.tune.yaml" <<'YAML'
name: mpi-tune
seed: 5
budget: 12
scenarios:
  - scenario: paper/straight-weak
    set: {duration: 20}
    draws: 3
    held_out: 2
    vary:
      initial_state.y: {uniform: [2, 8]}
parameters:
  - {key: controller.aftc.k_psi, min: 1, max: 50, scale: log}
  - {key: controller.aftc.Delta, min: 2, max: 40, scale: log}
objective:
  terms: {iea_ye: 1}
YAML
TUNE=(tune "$WORK/t.tune.yaml" --quiet --no-figures)
same_tune() {  # same_tune DIR: the outputs of DIR equal the threaded tuning run's
  for f in evals.csv tune.md tuned.yaml; do diff "$WORK/tune-threaded/$f" "$1/$f"; done
  echo "ci-mpi: $1: identical to the threaded tuning run"
}
"$COX" "${TUNE[@]}" --threads 2 --out "$WORK/tune-threaded" >/dev/null
"${MPIRUN[@]}" -n 2 "$COX" "${TUNE[@]}" --threads 1 --out "$WORK/tune-mpi2" >/dev/null
same_tune "$WORK/tune-mpi2"
"${MPIRUN[@]}" -n 3 "$COX" "${TUNE[@]}" --threads 1 --out "$WORK/tune-mpi3" >/dev/null
same_tune "$WORK/tune-mpi3"
# Resume under mpirun: the header, 4 candidates and half a line kept.
mkdir -p "$WORK/tune-resume"
cp "$WORK/tune-threaded/tune.spec.yaml" "$WORK/tune-resume/"
{
  sed -n '1,5p' "$WORK/tune-threaded/evals.csv"
  sed -n '6p' "$WORK/tune-threaded/evals.csv" | head -c 30
} >"$WORK/tune-resume/evals.csv"
"${MPIRUN[@]}" -n 2 "$COX" "${TUNE[@]}" --threads 1 --resume --out "$WORK/tune-resume" >/dev/null
same_tune "$WORK/tune-resume"
echo "ci-mpi: ok"
