#!/usr/bin/env bash
# device_run.sh STAGE...: the GPU jobs of a device session, each logged to $OUT/STAGE.log.
#   tests   the CPU test suite on cuda:0 (tests that need the CPU compiler, rerun or pxr skipped)
#   checks  benchmarks/gpu_checks.py (tube crush, run-to-run agreement)
#   bench   benchmarks/bench_cycle.py hex/shell 10k..2M and the tube with contact
#   fine    the tube crush with a 1.25 mm mesh (mesh convergence, too slow for the CPU)
#   gtests  the rigid-body, capture and contact tests on cuda:0 (tiled reductions, broad-phase replay)
#   ctests  the capture and contact tests on cuda:0 (graphs, concurrent branches, the broad phase in a branch)
#   truck   bench_cycle.py, the fine truck (h 18 mm), per-kernel times (shells fused and split: SHELLS=both;
#           force sources concurrent and one after another: CONC=both)
#   shell   bench_cycle.py, the 1M-shell plate, per-kernel times
#   tube200 bench_cycle.py, the 200k tube with contact, per-kernel times
#   variants bench_kernel_variants.py, 1M shells: block sizes, register caps (+ $VEXTRA: --extra N=F)
#   shellcmp bench_kernel_variants.py, 1M shells: the shell kernel as shipped (blocks 128, 256, 64),
#           and against an older source $OLD_SHELL where given (it must compile against today's
#           materials module: session 10's, a9ccb90, no longer does since the returns' signatures changed)
#   regs    kernel_registers.py (registers per thread, as compiled there)
#   hgcap   hashgrid_capture_check.py: do two wp.HashGrid builds replay correctly from one graph?
#   tstart  truck_start.py: the fine linear track's first 3 ms on cuda (as is, without self
#           contact, without graphs), per-part energies and failed welds to compare with the CPU's
#   tstart1 the first of tstart's runs only (graphs, self contact): the quick look
#   diverge truck_diverge.py: one cycle on cuda from each CPU state in diag/ (state_K.npz), then
#           the fine linear track's first 1000 cycles with and without graphs, nodal states
#           at checkpoints, compared there with diag/diverge_cpu.npz (the CPU's, where carried)
#   cmap    contact_work_map.py: the fine idle's contact work per node and part at 10 and 30 ms
#           (a contact that makes energy names its nodes)
#   heading truck_heading.py: the fine linear track's body yaw and steering angles, 0.7 s
#           (+ $HEADING_ARGS, e.g. "--param CRGYPOS=38")
#   moments steering_moments.py: the road's moments about the front kingpins, fine mesh, 100-300 ms
#           (+ $HEADING_ARGS)
#   ncu_shell, ncu_tube, ncu_truck  Nsight Compute (--set full) on the 1M plate's, the 200k tube's and
#           the fine truck's largest kernels (benchmarks/ncu_profile.py; $NCU_RE: other kernels), details in the log
#   nsbcs   bench_cycle.py, the fine truck and the 200k tube at NSBCS values $NSBCS (default 10,40: the margin covers that many cycles)
#   cmp     bench_cycle.py, the fine truck and the 200k tube (--cycles $CYCLES, default 2000), for this tree and
#           then for each older tree in $BASES (folders holding warpcrash/ benchmarks/ scenarios/, e.g. git archives)
#   cond    conditional_cost.py: the fine truck and the 200k tube, the broad phase's conditional node every
#           cycle, every K, or none; the trigger once more before the fork ($COND_ARGS, e.g. "--every 8,16")
#   lt      the fine-mesh linear track (WARPCRASH_TRUCK_H=18), results in $OUT/lt
#   idle    the fine-mesh idle run, results in $OUT/idle
# Each stage's time limit is T_<STAGE> seconds where set (e.g. T_lt=520).
# Warp must be importable (SH/device/with-warp sets PYTHONPATH).
set -u
OUT=${OUT:-/tmp/out}
mkdir -p "$OUT"
export PYTHONPATH="${PYTHONPATH:-}:$PWD"
nvidia-smi --query-gpu=name,memory.total,clocks.max.sm --format=csv > "$OUT/gpu.txt" 2>&1
git log -1 --oneline > "$OUT/commit.txt" 2>/dev/null || true
for st in "$@"; do
  case $st in
    tests)  WARPCRASH_TEST_DEVICE=cuda:0 timeout 500 python3 -m pytest -q -p no:cacheprovider tests \
              -k "not cli and not deck and not round_trip and not replay and not usd and not rerun" ;;
    checks) timeout 400 python3 benchmarks/gpu_checks.py --device cuda ;;
    bench)  timeout 400 python3 benchmarks/bench_cycle.py --kinds hex,shell --sizes 10000,100000,1000000,2000000 ;;
    tube)   timeout 420 python3 benchmarks/bench_cycle.py --kinds tube --sizes 20000,200000 --precrush 0.5 ;;
    fine)   timeout 500 python3 benchmarks/gpu_checks.py --device cuda --h 1.25 --repeat-end 0.5 ;;
    gtests) WARPCRASH_TEST_DEVICE=cuda:0 timeout ${T_gtests:-200} python3 -m pytest -q -p no:cacheprovider \
              tests/test_rigid.py tests/test_capture.py tests/test_contact.py ;;
    ctests) WARPCRASH_TEST_DEVICE=cuda:0 timeout ${T_ctests:-200} python3 -m pytest -q -p no:cacheprovider \
              tests/test_capture.py tests/test_contact.py tests/test_scan.py -k "not deck" ;;
    truck)  timeout ${T_truck:-300} python3 benchmarks/bench_cycle.py --kinds truck --sizes 166783 --kernels --shells ${SHELLS:-both} --concurrent ${CONC:-both} ;;
    shell)  timeout ${T_shell:-200} python3 benchmarks/bench_cycle.py --kinds shell --sizes 1000000 --kernels --shells ${SHELLS:-both} ;;
    tube200) timeout ${T_tube200:-300} python3 benchmarks/bench_cycle.py --kinds tube --sizes 200000 --precrush 0.3 --kernels --shells ${SHELLS:-both} --concurrent ${CONC:-both} ;;
    nsbcs)  timeout ${T_nsbcs:-300} python3 benchmarks/bench_cycle.py --kinds truck --sizes 166783 --nsbcs ${NSBCS:-10,40} &&
            timeout ${T_nsbcs:-300} python3 benchmarks/bench_cycle.py --kinds tube --sizes 200000 --precrush 0.3 --nsbcs ${NSBCS:-10,40} ;;
    cmp)    for d in . ${BASES:-}; do echo "== tree $d"; (cd "$d" && export PYTHONPATH="$PWD:${PYTHONPATH}" &&
              timeout ${T_cmp:-300} python3 benchmarks/bench_cycle.py --kinds truck --sizes 166783 --cycles ${CYCLES:-2000} &&
              timeout ${T_cmp:-300} python3 benchmarks/bench_cycle.py --kinds tube --sizes 200000 --precrush 0.3 --cycles ${CYCLES:-2000}); done ;;
    cond)   timeout ${T_cond:-300} python3 benchmarks/conditional_cost.py ${COND_ARGS:-} ;;
    variants) timeout ${T_variants:-300} python3 benchmarks/bench_kernel_variants.py --n 1000000 \
              --only "base,block 256,block 64,maxreg 168/128,maxreg 128/256,maxreg 128/128,maxreg 96/128,${VONLY:-}" ${VEXTRA:-} ;;
    shellcmp) timeout ${T_shellcmp:-200} python3 benchmarks/bench_kernel_variants.py --n 1000000 \
              --only "base,block 256,block 64${OLD_SHELL:+,old}" ${OLD_SHELL:+--extra old="$OLD_SHELL"} ;;
    regs)   timeout 120 python3 benchmarks/kernel_registers.py ;;
    hgcap)  timeout 120 python3 benchmarks/hashgrid_capture_check.py --device cuda:0 ;;
    tstart) timeout ${T_tstart:-300} python3 benchmarks/truck_start.py --device cuda --end 3.0 &&
            timeout ${T_tstart:-300} python3 benchmarks/truck_start.py --device cuda --end 3.0 --no-self-contact &&
            timeout ${T_tstart:-300} python3 benchmarks/truck_start.py --device cuda --end 3.0 --no-graph ;;
    tstart1) timeout ${T_tstart:-300} python3 benchmarks/truck_start.py --device cuda --end ${END_tstart:-3.0} ;;
    diverge) for f in diag/state_*[0-9].npz; do [ -f "$f" ] && timeout 200 python3 benchmarks/truck_diverge.py --restart "$f" --device cuda; done;
            timeout ${T_diverge:-300} python3 benchmarks/truck_diverge.py --device cuda --out "$OUT" &&
            timeout ${T_diverge:-300} python3 benchmarks/truck_diverge.py --device cuda --out "$OUT" --no-graph &&
            for f in diag/diverge_cpu.npz; do [ -f "$f" ] && python3 benchmarks/truck_diverge.py --compare "$OUT/diverge_cuda.npz" "$f" &&
            python3 benchmarks/truck_diverge.py --compare "$OUT/diverge_cuda_nograph.npz" "$f"; done; rm -f "$OUT"/diverge_*.npz ;;
    cmap)   timeout ${T_cmap:-200} python3 benchmarks/contact_work_map.py --scenario idle --times 10,30 --out "$OUT" ;;
    heading) timeout ${T_heading:-300} python3 benchmarks/truck_heading.py ${HEADING_ARGS:-} ;;
    moments) timeout ${T_moments:-300} python3 benchmarks/steering_moments.py --self-contact ${HEADING_ARGS:-} ;;
    ncu_*)  k=${st#ncu_}; case $k in
              shell) args="--kind shell --size 1000000"; re="shell_bt_forces|node_update"; n=4 ;;
              tube)  args="--kind tube --size 200000 --precrush 0.3"; re="shell_bt_forces|node_update|contact_nodes_to_segments|contact_candidates"; n=8 ;;
              truck) args="--kind truck --size 166783"; re="shell_bt_forces|node_update|contact_nodes_to_segments|beam_forces|hex_internal_forces|contact_candidates"; n=12 ;;
            esac
            re=${NCU_RE:-$re}
            timeout ${T_ncu:-300} ncu --clock-control none --profile-from-start off --kernel-name "regex:$re" \
              --launch-skip ${NCU_SKIP:-6} --launch-count ${NCU_N:-$n} --set full --import-source no \
              -o "$OUT/ncu_$k" python3 benchmarks/ncu_profile.py $args &&
            ncu --import "$OUT/ncu_$k.ncu-rep" --page details ;;
    lt|idle) sc=$st; [ $st = lt ] && sc=linear_track
            T=T_$st; WARPCRASH_TRUCK_H=18 timeout ${!T:-540} python3 -m warpcrash.cli run scenarios/$sc.py \
              --device cuda --out "$OUT/$st" && python3 -m warpcrash.vehicles.checks $sc "$OUT/$st" --h 18 ;;
    *) echo "unknown stage $st" ;;
  esac > "$OUT/$st.log" 2>&1
  echo "$st rc $?" | tee -a "$OUT/rc.txt"
  tail -5 "$OUT/$st.log"
done
touch "$OUT/done"
