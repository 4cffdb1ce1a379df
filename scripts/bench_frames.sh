#!/usr/bin/env bash
# Repeatability of refine-openings (paper 001 section 6.3.1: the window's 6
# planes found 83 times out of 100): one TLS scan of samples/frames.json is
# converted once, then N seeded Kinect v2 captures of each opening (noise seed
# = run) are refined; a run succeeds for an opening when it is refined and
# its dimensions (windows: width, height, frame bar, depth and offset; doors:
# clear width, height, jamb depth) are within TOL_MM of the truth.
# Prints per-window success counts and error statistics (mm), writes
# OUT/bench.json. Usage: scripts/bench_frames.sh [RUNS=100] [OUT=/tmp/bench_frames] [TOL_MM=5]
# Environment: POSE_ERROR_M / POSE_ERROR_DEG (default 0) write each capture
# off its pose by a seeded motion of that size (simulate --pose-error-*),
# ALIGN (default given) is --refine-align, STATIONS (default "1 2 3") the captures,
# REFINE_ARGS more refine-openings options (e.g. "--refine-planes mlesac");
# the pose methods and the residual of
# the final pose at each opening (mm, degrees) are reported too.
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${1:-100}
OUT=${2:-/tmp/bench_frames}
TOL=${3:-5}
BIN=${SCAN2BIM:-build/src/app/scan2bim}
SCENE=samples/frames.json
mkdir -p "$OUT"
[ -f "$OUT/model/report.json" ] || {
  "$BIN" simulate -q "$SCENE" -o "$OUT/tls.ply" --stations 0 --tls-step-deg ${TLS_STEP_DEG:-0.5}
  "$BIN" convert -q "$OUT/tls.ply" -o "$OUT/model" --formats json
}
for ((i = 1; i <= RUNS; i++)); do
  [ -f "$OUT/run$i/refine.json" ] && continue
  for st in ${STATIONS:-1 2 3}; do
    "$BIN" simulate -q "$SCENE" -o "$OUT/k2_${st}_$i.ply" --sensor kinect2 --stations $st --seed $i \
      --pose-error-m ${POSE_ERROR_M:-0} --pose-error-deg ${POSE_ERROR_DEG:-0}
  done
  mkdir -p "$OUT/run$i"
  clouds=()
  for st in ${STATIONS:-1 2 3}; do
    cp "$OUT/k2_${st}_$i.truth.json" "$OUT/run$i/k2_$st.truth.json"
    clouds+=("$OUT/k2_${st}_$i.ply")
  done
  "$BIN" refine-openings -q "$OUT/model" "${clouds[@]}" -o "$OUT/run$i" --refine-align ${ALIGN:-given} \
    ${REFINE_ARGS:-} 2>"$OUT/run$i/stderr.txt" || true
  rm -f "$OUT"/k2_*_"$i".ply "$OUT"/k2_*_"$i".truth.json
done
python3 - "$OUT" "$RUNS" "$TOL" "${STATIONS:-1 2 3}" <<'PY'
import json, math, sys
out, runs, tol = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]) / 1000
stations = [int(x) for x in sys.argv[4].split()]
truth = json.load(open(f"{out}/tls.truth.json"))
wins = []
for e in truth["elements"]:
    d = e.get("detail")
    if e["class"] == "window":
        st = d["sill_thickness_m"]
        wins.append(dict(id=e["id"], c=(e["center"][0], e["center"][1]),
                         width=e["width"], height=e["height"] - st, frame_bar=d["frame_bar_m"],
                         frame_depth=d["frame_depth_m"], frame_offset=d["frame_offset_m"],
                         keys=["width", "height", "frame_bar", "frame_depth", "frame_offset"]))
    elif e["class"] == "door":
        wins.append(dict(id=e["id"], c=(e["center"][0], e["center"][1]), width=d["clear_width_m"],
                         height=d["clear_height_m"], reveal_depth=d["jamb_depth_m"],
                         keys=["width", "height", "reveal_depth"]))
stats = {w["id"]: dict(ok=0, refined=0, err={k: [] for k in w["keys"]}, mean=[], rms=[],
                       pose_mm=[], pose_deg=[]) for w in wins}
def mat(v): return [[float(v[4 * r + c]) for c in range(4)] for r in range(4)]
def mul(a, b): return [[sum(a[r][k] * b[k][c] for k in range(4)) for c in range(4)] for r in range(4)]
methods, failed = {}, []
for i in range(1, runs + 1):
    try: doc = json.load(open(f"{out}/run{i}/refine.json"))
    except OSError:
        try: failed.append((i, open(f"{out}/run{i}/stderr.txt").read().strip().splitlines()[-1]))
        except (OSError, IndexError): failed.append((i, "?"))
        continue
    errs_T = []
    for st in stations:
        t = json.load(open(f"{out}/run{i}/k2_{st}.truth.json")).get("pose_error")
        errs_T.append([list(map(float, r)) for r in t["transform"]] if t else
                      [[float(r == c) for c in range(4)] for r in range(4)])
    for p in doc["poses"]: methods[p["method"]] = methods.get(p["method"], 0) + 1
    for o in doc["openings"]:
        if not o["ok"]: continue
        for k, p in enumerate(doc["poses"]):
            if p.get("opening", o["opening"]) != o["opening"]: continue
            T = mul(mul(mat(o["registration"]["transform"]), mat(p["transform"])), errs_T[k])
            at = o["local_frame"]["origin"]
            mv = [sum(T[r][c] * at[c] for c in range(3)) + T[r][3] - at[r] for r in range(3)]
            tr = max(-1.0, min(1.0, (T[0][0] + T[1][1] + T[2][2] - 1) / 2))
            pose = (math.sqrt(sum(x * x for x in mv)), math.degrees(math.acos(tr)))
            break
        else: pose = None
        W, H = o["width_m"], o["height_m"]
        org, u = o["local_frame"]["origin"], o["local_frame"]["u"]
        c = (org[0] + 0.5 * W * u[0], org[1] + 0.5 * W * u[1])
        w = min(wins, key=lambda w: math.hypot(w["c"][0] - c[0], w["c"][1] - c[1]))
        s = stats[w["id"]]; s["refined"] += 1
        if pose: s["pose_mm"].append(pose[0]); s["pose_deg"].append(pose[1] / 1000)
        errs = {k: o[k + "_m"] - w[k] for k in w["keys"]}
        for k in w["keys"]: s["err"][k].append(errs[k])
        s["mean"].append(o["cloud_to_mesh_mean_mm"]); s["rms"].append(o["cloud_to_mesh_rms_mm"])
        s["ok"] += all(abs(v) <= tol for v in errs.values())
def ms(v):
    if not v: return "-"
    m = sum(v) / len(v); r = math.sqrt(sum(x * x for x in v) / len(v))
    return f"{1000*m:+.1f}/{1000*r:.1f}/{1000*max(abs(x) for x in v):.1f}"
print(f"runs {runs}, tolerance {tol*1000:.0f} mm; errors mm as mean/RMS/max over refined runs")
print("pose methods:", methods, f"; runs failed: {len(failed)}")
for i, why in failed[:5]: print(f"  run {i}: {why}")
for wid, s in stats.items():
    print(f"{wid}: refined {s['refined']}/{runs}, all within tolerance {s['ok']}/{runs}")
    for k in s["err"]: print(f"  {k:13s} {ms(s['err'][k])}")
    if s["pose_mm"]: print(f"  pose residual at the opening mm {ms(s['pose_mm'])}, deg {ms(s['pose_deg'])}")
    if s["mean"]:
        print(f"  cloud-to-mesh mean {sum(s['mean'])/len(s['mean']):+.2f} mm, RMS {sum(s['rms'])/len(s['rms']):.2f} mm (averaged over runs)")
json.dump({k: dict(ok=v["ok"], refined=v["refined"], errors_m=v["err"], c2m_mean_mm=v["mean"],
                   c2m_rms_mm=v["rms"], pose_residual_m=v["pose_mm"],
                   pose_residual_kdeg=v["pose_deg"]) for k, v in stats.items()}, open(f"{out}/bench.json", "w"), indent=1)
PY
