# The two commands of the README, and a few conveniences. Each target installs what it needs first.
#   make all    the main job: the quick reproduction of the paper -> results/quick/paper/paper.pdf
#   make test   build and pass the whole test suite (it includes the ci profile of the pipeline, end to end)
#   make check-reproduction PROFILE=ci    a run of a profile against its record in reproduction/PROFILE/
#   make record-reproduction PROFILE=paper   writes that record from a run of the profile
#   make performance   every benchmark of the performance issues, ending with a summary (about 10-20 min)
#   make issue19   issue 19's measurements on an AVX2-only machine, unattended and resumable: make performance,
#                  make paper PROFILE=paper JOBS=2, the analyses and a BENCHMARKS.md draft in results/issue19/
#                  (about 3 h; ISSUE19_FLAGS="--allow-avx512 ..." passes options, bench/issue19-avx2.sh --help)
#   make help      this list
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
PROFILE ?= quick
DEM = $(BUILD)/src/app/dem
FIT = $(BUILD)/src/fit/janssen-fit

RESULTS = results/$(PROFILE)
RECORD = reproduction/$(PROFILE)
PYTHON = /usr/bin/python3
PERFORMANCE_OUT ?= /tmp/janssen-performance
ISSUE19_OUT ?= results/issue19
ISSUE19_FLAGS ?=

.PHONY: all paper test build programs deps deps-pipeline demo bench performance sanitize slurm-test clean \
        check-reproduction record-reproduction issue19 help

all: paper

deps:
	scripts/install-deps.sh build

deps-pipeline:
	scripts/install-deps.sh all

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j$(JOBS)

# Only the two programs the pipeline runs (faster than the whole build with its tests).
programs: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j$(JOBS) --target dem janssen-fit

# The study pipeline on one profile (quick by default; make paper PROFILE=paper for the real reproduction).
# Each invocation appends its wall time to results/PROFILE/pipeline-times.tsv (start, end, seconds, cores,
# exit status, and DEM_SIMD: the SIMD level it forced, or "best" when unset), which the reproduction record
# reports as the time taken.
paper: deps-pipeline programs
	@mkdir -p $(RESULTS)
	@start=$$(date -u +%s); snakemake --cores $(JOBS) --config profile=$(PROFILE) build_dir=$(BUILD); rc=$$?; \
	  end=$$(date -u +%s); printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$$(date -u -d @$$start '+%F %T UTC')" \
	  "$$(date -u -d @$$end '+%F %T UTC')" $$((end - start)) $(JOBS) $$rc "$${DEM_SIMD:-best}" \
	  >> $(RESULTS)/pipeline-times.tsv; exit $$rc
	@echo "paper: results/$(PROFILE)/paper/paper.pdf"

# Runs the profile (if not done) and checks its key numbers against the committed record reproduction/PROFILE/
# (docs/reproduction.md): fails on any number outside the record's repeat scatter.
check-reproduction: paper
	$(PYTHON) study/scripts/check_reproduction.py --record $(RECORD) --results $(RESULTS)

# Runs the profile (if not done) and writes its reproduction record reproduction/PROFILE/ (the paper PDF, the
# fits, the generated tables and macros, the runs as CSV, a README with commit, machine, time and claims).
# COMPARE_WITH=reproduction/quick sets another record's verdicts beside this one's in the README.
record-reproduction: paper
	$(PYTHON) study/scripts/record_reproduction.py --profile $(PROFILE) --results $(RESULTS) --record $(RECORD) \
	  $(if $(COMPARE_WITH),--compare-with $(COMPARE_WITH))

test: deps-pipeline build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# A small silo filled batch-wise, then its slab profile (results/demo/).
demo: build
	mkdir -p results/demo
	$(DEM) check scenes/demo-silo.yaml
	$(DEM) run scenes/demo-silo.yaml --out results/demo/silo.h5
	$(DEM) profile results/demo/silo.h5
	$(FIT) case results/demo/silo.h5 --name demo --out results/demo/fit

# The unit, physics and program tests under AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/);
# the simulations run about 10 times slower there, hence the long per-test timeout.
sanitize: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DJANSSEN_SANITIZE=ON -DJANSSEN_BUILD_BENCHMARKS=OFF
	cmake --build build-asan -j$(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --test-dir build-asan --output-on-failure -j$(JOBS) --timeout 3600 -L "unit|physics|program"

# The SLURM profile on a real one-node SLURM cluster started on this machine (as root; installs slurm-wlm,
# slurmdbd, munge, mariadb-server): the ci profile through sbatch, compared with a local run (about 7 min on 2 cores).
slurm-test: programs
	scripts/install-deps.sh slurm
	SNAKEMAKE=/usr/bin/snakemake SOURCE_DIR=$(CURDIR) BUILD_DIR=$(abspath $(BUILD)) \
	  WORK_DIR=$(abspath $(BUILD))/slurm-test bash tests/pipeline/slurm_cluster.sh

bench: build
	bench/run-benchmarks.sh $(BUILD)

# Every benchmark of the performance issue: the base case end to end, ours against LIGGGHTS, cost against size
# (needs liggghts and openmpi-bin; about 10 min on 2 idle cores with a warm compiler cache; figures in /tmp/janssen-performance).
performance: build
	bench/run-performance.sh --build $(BUILD) --out $(PERFORMANCE_OUT)

# Issue 19's AVX2-only measurements in one unattended command; given again after a stop it resumes (a finished
# step is not redone). It runs `make performance` and `make paper` itself; it refuses an AVX-512 CPU unless
# ISSUE19_FLAGS=--allow-avx512 (bench/issue19-avx2.sh --help says what each step takes).
issue19:
	bench/issue19-avx2.sh --build $(BUILD) --out $(ISSUE19_OUT) $(ISSUE19_FLAGS)

help:
	@sed -n '/^# The two commands/,/^[^#]/p' $(firstword $(MAKEFILE_LIST)) | sed '$$d'

clean:
	rm -rf $(BUILD)
