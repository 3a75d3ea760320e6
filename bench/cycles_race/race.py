#!/usr/bin/env python3
"""Race smear against Blender Cycles at equal resolution, samples and path length.

    python3 bench/cycles_race/race.py --smear build/lead/bin/smear [--quick]

For every scene: a converged reference from EACH renderer, then each renderer at
several spp, timed (2 threads each), and the error of every render against the
references. The figure issue 5 asks about is the time-to-equal-error ratio: for
smear's error at N spp, how long Cycles needs to reach the same error
(interpolated on the log-log error/time curve), divided by smear's time. The
target is >= 2.

Exit 77 (the "skipped" code of ctest and automake) when Blender is not installed.
Needs only python3's standard library and oiiotool (OpenImageIO, already a smear
dependency) to read the EXRs. See README.md in this folder for the method.
"""

import argparse
import json
import math
import os
import re
import resource
import shutil
import subprocess
import sys
import time
from array import array

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))

# name, scene file, frame. The first is the model-free check: both renderers
# integrate the same Lambertian-only, environment-lit scene.
SCENES = [
    ("diffuse_env", os.path.join(HERE, "scenes", "diffuse_env.toml"), 1),
    ("demo", os.path.join(REPO, "scenes", "demo.toml"), 12),
    ("bench", os.path.join(REPO, "scenes", "bench.toml"), 24),
    # What the first three lack: light only from emissive quads (and a moving
    # rough metal ball); eight sphere lights of 100:1 power, a glass ball.
    ("area_lights", os.path.join(HERE, "scenes", "area_lights.toml"), 12),
    ("many_lights", os.path.join(HERE, "scenes", "many_lights.toml"), 1),
]

# The per-pixel relative error's regulariser: (x - r)^2 / (r^2 + EPS). 0.01 is the
# usual choice (Rousselle et al. 2011 and most denoising papers): it keeps pixels
# near black from dominating the mean.
REL_EPS = 0.01


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--smear", default=os.path.join(REPO, "build", "lead", "bin", "smear"))
    p.add_argument("--blender", default="blender")
    p.add_argument("--work", default=os.path.join(REPO, "build", "cycles_race"),
                   help="folder for renders and logs")
    p.add_argument("--results", help="markdown table (JSON beside it); default WORK/results.md")
    p.add_argument("--scenes", nargs="+",
                   help="subset (space- or comma-separated) of: " + " ".join(s[0] for s in SCENES))
    p.add_argument("--quick", action="store_true",
                   help="512-spp references and 4/16/64 spp (a few minutes)")
    p.add_argument("--spp", type=int, nargs="+", help="test spp (default 16 64 256)")
    p.add_argument("--ref-spp", type=int, help="reference spp for both renderers (default 2048; 512 with --quick)")
    p.add_argument("--resolution", default="320x180")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--reuse-references", action="store_true",
                   help="keep references already rendered with the same settings")
    p.add_argument("--calibrate", action="store_true",
                   help="only the sphere-light check (scenes/calibrate_light.toml)")
    a = p.parse_args()
    if a.spp is None:
        a.spp = [4, 16, 64] if a.quick else [16, 64, 256]
    if a.ref_spp is None:
        a.ref_spp = 512 if a.quick else 2048
    if a.scenes:
        a.scenes = [n for arg in a.scenes for n in arg.split(",") if n]
    a.results = a.results or os.path.join(a.work, "results.md")
    return a


def loadavg():
    with open("/proc/loadavg") as f:
        return [float(x) for x in f.read().split()[:3]]


def run(cmd, log):
    """Wall and CPU (user + sys) seconds of one child process. CPU time is the figure
    to trust more when other engineers' builds load the 2 cores."""
    with open(log, "w") as f:
        f.write(" ".join(cmd) + "\n")
        f.flush()
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        sys.exit(f"race.py: error: {cmd[0]} exited {r.returncode}; see {log}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


# ---------------------------------------------------------------- images


def read_rgb(exr, work):
    """RGB floats of an EXR, interleaved, via oiiotool -> FITS (a 2880-byte-block text
    header, then big-endian IEEE floats): no numpy in Debian's python3 here, and FITS is
    the simplest float format this OpenImageIO (2.4) both writes and documents."""
    fits = os.path.join(work, "tmp_read.fits")
    subprocess.run(["oiiotool", exr, "--ch", "R,G,B", "-d", "float", "-o", fits], check=True)
    with open(fits, "rb") as f:
        data = f.read()
    os.remove(fits)
    cards, offset = {}, 0
    while True:
        block = data[offset:offset + 2880]
        offset += 2880
        done = False
        for i in range(0, 2880, 80):
            card = block[i:i + 80].decode("ascii")
            if card.startswith("END"):
                done = True
                break
            if card[8:10] == "= ":
                cards[card[:8].strip()] = card[10:].split("/")[0].strip()
        if done or offset >= len(data):
            break
    if cards.get("BITPIX") != "-32" or cards.get("NAXIS1") != "3":
        sys.exit(f"race.py: error: {exr}: unexpected FITS layout {cards}")
    w, h = int(cards["NAXIS2"]), int(cards["NAXIS3"])
    px = array("f")
    px.frombytes(data[offset:offset + 12 * w * h])
    if sys.byteorder == "little":
        px.byteswap()
    return w, h, px


def errors(test, ref):
    """relRMSE = sqrt(mean (x-r)^2/(r^2+eps)), nRMSE = RMSE / mean(r), mean(x)/mean(r)."""
    sq = rel = sx = sr = 0.0
    eps = REL_EPS
    for x, r in zip(test, ref):
        d = x - r
        sq += d * d
        rel += d * d / (r * r + eps)
        sx += x
        sr += r
    n = len(ref)
    return {"rel_rmse": math.sqrt(rel / n), "nrmse": math.sqrt(sq / n) / (sr / n),
            "mean_ratio": sx / sr}


def exr_metadata(exr):
    out = subprocess.run(["oiiotool", "--info", "-v", exr], capture_output=True, text=True).stdout
    meta = {}
    for key in ("render_time", "synchronization_time", "total_time"):
        m = re.search(r"cycles\.[^.]+\." + key + r': "(?:(\d+):)?(\d+):(\d+\.\d+)"', out)
        if m:
            meta[key] = 3600 * int(m.group(1) or 0) + 60 * int(m.group(2)) + float(m.group(3))
    return meta


# ---------------------------------------------------------------- renderers


def render_smear(a, scene, frame, spp, out, seed):
    stats = out + ".stats.json"
    load = loadavg()
    wall, cpu = run([a.smear, "render", scene, "--frame", str(frame), "--spp", str(spp), "--out", out,
                "--float", "--threads", str(a.threads), "--resolution", a.resolution,
                "--seed", str(seed), "--quiet", "--stats", stats], out + ".log")
    with open(stats) as f:
        fr = json.load(f)["frames"][0]
    return {"renderer": "smear", "spp": spp, "file": out, "load_before": load,
            "process_s": wall, "process_cpu_s": cpu,
            # the render proper: BVH build + tracing, not mesh loading or the EXR write
            "render_s": fr["wall_seconds"] - fr["write_seconds"],
            "trace_s": fr["trace_seconds"], "trace_cpu_s": fr["trace_cpu_seconds"],
            "bvh_s": fr["bvh_build_seconds"],
            "mrays_per_s": fr["mrays_per_second"]}


def render_cycles(a, scene, frame, spp, out, seed):
    w, h = a.resolution.split("x")
    timing = out + ".timing.json"
    load = loadavg()
    wall, cpu = run([a.blender, "--background", "--factory-startup", "--python-exit-code", "3",
                "--python", os.path.join(HERE, "to_blender.py"), "--",
                "--scene", scene, "--smear", os.path.abspath(a.smear), "--frame", str(frame),
                "--spp", str(spp), "--width", w, "--height", h, "--threads", str(a.threads),
                "--seed", str(seed), "--out", out, "--timing-json", timing], out + ".log")
    with open(timing) as f:
        t = json.load(f)
    meta = exr_metadata(out)
    return {"renderer": "cycles", "spp": spp, "file": out, "load_before": load,
            "process_s": wall, "process_cpu_s": cpu,  # Blender start-up + scene build + render + write
            "render_s": t["render_call_s"],  # bpy.ops.render.render: sync, BVH, render, write
            "trace_s": meta.get("render_time"),  # Cycles' own: after synchronisation
            "cycles_total_s": meta.get("total_time"), "cycles_sync_s": meta.get("synchronization_time"),
            "scene_build_s": t["scene_build_s"], "warnings": t["warnings"]}


RENDERERS = {"smear": render_smear, "cycles": render_cycles}


def reference(a, name, scene, frame, renderer):
    out = os.path.join(a.work, f"{name}.ref.{renderer}.{a.ref_spp}spp.exr")
    info = out + ".json"
    key = {"scene": scene, "frame": frame, "spp": a.ref_spp, "resolution": a.resolution,
           "mtime": os.path.getmtime(scene)}
    if a.reuse_references and os.path.exists(info):
        with open(info) as f:
            cached = json.load(f)
        if cached.get("key") == key and os.path.exists(out):
            return cached["run"]
    # A seed no test render uses: the reference's noise is independent of theirs.
    r = RENDERERS[renderer](a, scene, frame, a.ref_spp, out, seed=1000003)
    with open(info, "w") as f:
        json.dump({"key": key, "run": r}, f)
    return r


# ---------------------------------------------------------------- analysis


def noise_corrected(err, spp, ref_spp):
    """Error against a reference that is itself noisy: E^2 = c/N + c/R for an unbiased
    estimator whose variance falls as 1/spp, so the error of the render alone is
    E / sqrt(1 + N/R). Only valid against the renderer's OWN reference."""
    return err / math.sqrt(1.0 + spp / ref_spp)


def time_at_error(points, target):
    """Time at which a renderer's error reaches `target`, by linear interpolation of
    log(error) against log(time) between its measured points (extrapolated along the
    end segment outside them). Returns (time, extrapolated)."""
    pts = sorted((t, e) for t, e in points if t and e and t > 0 and e > 0)
    if len(pts) < 2:
        return None, True
    lp = [(math.log(t), math.log(e)) for t, e in pts]
    lt = math.log(target)
    for (t0, e0), (t1, e1) in zip(lp, lp[1:]):
        if min(e0, e1) <= lt <= max(e0, e1) and e0 != e1:
            return math.exp(t0 + (lt - e0) * (t1 - t0) / (e1 - e0)), False
    (t0, e0), (t1, e1) = (lp[0], lp[1]) if lt > lp[0][1] else (lp[-2], lp[-1])
    if e1 == e0:
        return None, True
    return math.exp(t0 + (lt - e0) * (t1 - t0) / (e1 - e0)), True


def analyse(a, name, refs, runs, images):
    ref_px = {r: images[refs[r]["file"]] for r in refs}
    agree = errors(ref_px["smear"], ref_px["cycles"])  # smear's ref against Cycles'
    # How far apart two converged images of the SAME renderer would be: both refs'
    # noise, estimated from the test renders against their own reference.
    rows = []
    for run_ in runs:
        px = images[run_["file"]]
        own = errors(px, ref_px[run_["renderer"]])
        other = errors(px, ref_px["cycles" if run_["renderer"] == "smear" else "smear"])
        run_["vs_own_ref"] = own
        run_["vs_other_ref"] = other
        run_["rel_rmse_own_corrected"] = noise_corrected(own["rel_rmse"], run_["spp"], a.ref_spp)
        rows.append(run_)
    # Expected ref-vs-ref relRMSE if they differed by noise only: each ref's error at
    # ref spp, extrapolated from its largest-spp test as 1/sqrt(spp).
    noise_floor = 0.0
    for r in ("smear", "cycles"):
        top = max((x for x in rows if x["renderer"] == r), key=lambda x: x["spp"])
        noise_floor += top["rel_rmse_own_corrected"] ** 2 * top["spp"] / a.ref_spp
    agree["noise_only_rel_rmse"] = math.sqrt(noise_floor)

    races = []
    for clock in ("trace_s", "render_s", "process_s", "process_cpu_s"):
        for basis in ("own", "cycles_ref"):
            def err(x):
                if basis == "own":
                    return x["rel_rmse_own_corrected"]
                return x["vs_own_ref"]["rel_rmse"] if x["renderer"] == "cycles" else \
                    x["vs_other_ref"]["rel_rmse"]
            cyc = [(x[clock], err(x)) for x in rows if x["renderer"] == "cycles"]
            for s in (x for x in rows if x["renderer"] == "smear"):
                tc, extrapolated = time_at_error(cyc, err(s))
                races.append({"clock": clock, "basis": basis, "smear_spp": s["spp"],
                              "smear_time_s": s[clock], "error": err(s),
                              "cycles_time_s": tc, "extrapolated": extrapolated,
                              "ratio": tc / s[clock] if tc and s[clock] else None})
    return {"scene": name, "references": refs, "reference_agreement": agree,
            "runs": rows, "races": races}


# ---------------------------------------------------------------- report


def fmt(x, digits=3):
    if x is None:
        return "-"
    if isinstance(x, float):
        return f"{x:.{digits}g}"
    return str(x)


def markdown(a, results, header):
    L = [f"# smear vs Cycles race", "", header, ""]
    for res in results:
        ag = res["reference_agreement"]
        L += [f"## {res['scene']}", "",
              f"References ({a.ref_spp} spp each): smear vs Cycles relRMSE {fmt(ag['rel_rmse'])} "
              f"(noise alone would give ~{fmt(ag['noise_only_rel_rmse'])}), nRMSE {fmt(ag['nrmse'])}, "
              f"mean(smear)/mean(Cycles) {fmt(ag['mean_ratio'], 4)}.", "",
              "| renderer | spp | trace s | render s | process s | process CPU s | load | "
              "relRMSE own ref (noise-corr.) | relRMSE vs Cycles ref | nRMSE own |",
              "|---|---|---|---|---|---|---|---|---|---|"]
        for r in res["runs"]:
            vs_cycles = r["vs_own_ref"] if r["renderer"] == "cycles" else r["vs_other_ref"]
            L.append(f"| {r['renderer']} | {r['spp']} | {fmt(r['trace_s'])} | {fmt(r['render_s'])} | "
                     f"{fmt(r['process_s'])} | {fmt(r.get('process_cpu_s'))} | {fmt(r['load_before'][0], 2)} | "
                     f"{fmt(r['rel_rmse_own_corrected'])} | {fmt(vs_cycles['rel_rmse'])} | "
                     f"{fmt(r['vs_own_ref']['nrmse'])} |")
        L += ["", "Time-to-equal-error: Cycles' time to reach smear's error / smear's time "
              "(> 1: smear faster; target >= 2). `*` = outside Cycles' measured range (extrapolated).", "",
              "| clock | error basis | smear spp | smear s | error | Cycles s | ratio |",
              "|---|---|---|---|---|---|---|"]
        for r in res["races"]:
            L.append(f"| {r['clock']} | {r['basis']} | {r['smear_spp']} | {fmt(r['smear_time_s'])} | "
                     f"{fmt(r['error'])} | {fmt(r['cycles_time_s'])} | "
                     f"{fmt(r['ratio'])}{'*' if r['extrapolated'] else ''} |")
        L.append("")
    return "\n".join(L)


def version(cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True).stdout.splitlines()[0].strip()
    except (OSError, IndexError):
        return "?"


def calibrate(a):
    scene = os.path.join(HERE, "scenes", "calibrate_light.toml")
    sm = render_smear(a, scene, 1, 1024, os.path.join(a.work, "calibrate.smear.exr"), 3)
    cy = render_cycles(a, scene, 1, 1024, os.path.join(a.work, "calibrate.cycles.exr"), 3)
    # The 4 x 4 pixels at the image centre: the point under the light.
    vals = {}
    for r in (sm, cy):
        w, h, px = read_rgb(r["file"], a.work)
        c = [px[3 * (y * w + x) + ch] for y in range(h // 2 - 2, h // 2 + 2)
             for x in range(w // 2 - 2, w // 2 + 2) for ch in range(3)]
        vals[r["renderer"]] = sum(c) / len(c)
    # The patch spans ~0.1 m on the plane (3.35 m away, seen obliquely); the irradiance
    # (cos^3 falloff from the point under the light) there is within ~0.2% of the centre's.
    analytic = 0.5 / math.pi * 100 / (4 * math.pi * 2.0 ** 2)
    print(json.dumps({"analytic": analytic, "smear": vals["smear"], "cycles": vals["cycles"],
                      "cycles_over_smear": vals["cycles"] / vals["smear"]}, indent=1))


def main():
    a = parse_args()
    if shutil.which(a.blender) is None:
        print(f"race.py: `{a.blender}` not found: install Blender (Debian: apt-get install blender) "
              "to race smear against Cycles; skipping.", file=sys.stderr)
        sys.exit(77)
    if not os.access(a.smear, os.X_OK):
        sys.exit(f"race.py: error: smear binary {a.smear!r} not found (build it or pass --smear)")
    if shutil.which("oiiotool") is None:
        sys.exit("race.py: error: oiiotool (OpenImageIO tools) is needed to read EXRs")
    os.makedirs(a.work, exist_ok=True)
    # Race a private copy: the shared build tree may relink smear mid-run.
    private = os.path.join(a.work, "smear.race-copy")
    shutil.copy2(a.smear, private)
    a.smear = private
    if a.calibrate:
        a.resolution = "64x64"
        calibrate(a)
        return
    chosen = [s for s in SCENES if not a.scenes or s[0] in a.scenes]
    if a.scenes and len(chosen) != len(a.scenes):
        sys.exit(f"race.py: error: unknown scene in {a.scenes}; known: {[s[0] for s in SCENES]}")
    t0 = time.perf_counter()
    results = []
    for name, scene, frame in chosen:
        print(f"race.py: {name}: references at {a.ref_spp} spp", file=sys.stderr)
        refs = {r: reference(a, name, scene, frame, r) for r in RENDERERS}
        runs = []
        for spp in a.spp:
            for r in RENDERERS:
                out = os.path.join(a.work, f"{name}.{r}.{spp}spp.exr")
                print(f"race.py: {name}: {r} {spp} spp", file=sys.stderr)
                runs.append(RENDERERS[r](a, scene, frame, spp, out, seed=1))
        images = {x["file"]: read_rgb(x["file"], a.work)[2] for x in list(refs.values()) + runs}
        results.append(analyse(a, name, refs, runs, images))
    header = (f"{version([a.smear, '--version'])}; {version([a.blender, '--version'])}; "
              f"{a.resolution}, {a.threads} threads, references {a.ref_spp} spp, "
              f"tests {a.spp} spp; whole run {time.perf_counter() - t0:.0f} s; "
              f"load average at the end {loadavg()}.")
    md = markdown(a, results, header)
    os.makedirs(os.path.dirname(os.path.abspath(a.results)), exist_ok=True)
    with open(a.results, "w") as f:
        f.write(md + "\n")
    with open(os.path.splitext(a.results)[0] + ".json", "w") as f:
        json.dump({"header": header, "results": results}, f, indent=1)
    print(md)


if __name__ == "__main__":
    main()
