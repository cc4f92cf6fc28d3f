#!/usr/bin/env bash
# device_poll.sh RES SECONDS: wait (at most SECONDS) for a background device_run.sh writing to RES
# (started with setsid, so it outlives the call), print its progress, and pack RES into
# $OUT/res.tgz (one file: the device tool returns at most 8); saved States (state_*.npz) beside it. Usage on the device machine:
#   OUT=/tmp/res setsid nohup bash benchmarks/device_run.sh gtests truck lt idle > /tmp/chain.log 2>&1 &
#   bash benchmarks/device_poll.sh /tmp/res 500
res=$1; lim=$2; t0=$(date +%s)
while [ ! -f "$res/done" ] && [ $(( $(date +%s) - t0 )) -lt "$lim" ]; do sleep 5; done
echo "== waited $(( $(date +%s) - t0 )) s; done: $([ -f "$res/done" ] && echo yes || echo no)"
cat "$res/rc.txt" 2>/dev/null
for f in "$res"/*.log; do echo "== $f"; tail -n 25 "$f"; done
tar -czf "$OUT/res.tgz" -C "$res" --exclude='*.tmp' --exclude='state_*' . 2>/dev/null
cp "$res"/state_*.npz "$OUT"/ 2>/dev/null  # saved States travel beside the archive (16 MB each at most)
ls -la "$OUT"
