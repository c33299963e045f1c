#!/usr/bin/python3
"""The OpenCV baseline for urushi's HDR step (paper section 4.1): Debevec-Malik calibration and merge with
cv2.createCalibrateDebevec() and cv2.createMergeDebevec(), all parameters at their defaults.

Reads a bracket sidecar ("urushi-bracket 1"), times calibrate, merge and both together (median of --runs runs
each), and writes OpenCV's merged radiance (.exr, or .npy: float32 H x W x 3 in RGB order) and its response
curve as an urushi response file (g = ln of OpenCV's linear response).

Needs Debian's python3-opencv and python3-numpy (/usr/bin/python3); nothing in the build uses this script.
"""
import argparse
import json
import os
import statistics
import sys
import time

os.environ.setdefault("OPENCV_IO_ENABLE_OPENEXR", "1")  # must precede the import of cv2

import cv2  # noqa: E402
import numpy as np  # noqa: E402


def fail(message):
    print(f"opencv_debevec: {message}", file=sys.stderr)
    sys.exit(1)


def load_bracket(path):
    try:
        with open(path, encoding="utf-8") as f:
            sidecar = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: cannot read the bracket sidecar: {e}")
    if sidecar.get("format") != "urushi-bracket 1" or not sidecar.get("shots"):
        fail(f"{path}: not an 'urushi-bracket 1' sidecar with shots")
    folder = os.path.dirname(os.path.abspath(path))
    images, times = [], []
    for shot in sidecar["shots"]:
        file = os.path.join(folder, shot["file"])
        image = cv2.imread(file, cv2.IMREAD_UNCHANGED)
        if image is None:
            fail(f"{file}: cannot read the shot")
        if image.dtype != np.uint8:
            fail(f"{file}: OpenCV's Debevec calibration takes 8-bit shots only")
        images.append(np.ascontiguousarray(image[:, :, :3]))  # BGR, alpha dropped
        times.append(float(shot["exposure_s"]))
    return images, np.array(times, dtype=np.float32)


def median_seconds(function, runs):
    samples = []
    result = None
    for _ in range(runs):
        start = time.perf_counter()
        result = function()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples), result


def read_response(path):
    try:
        with open(path, encoding="utf-8") as f:
            rows = [line.split() for line in f if line.strip() and not line.startswith("#")]
    except OSError as e:
        fail(f"{path}: {e}")
    if rows[:1] != [["urushi-response", "1"]] or rows[1][:1] != ["levels"] or int(rows[1][1]) != 256:
        fail(f"{path}: not an 'urushi-response 1' file with 256 levels")
    if len(rows) != 258 or any(len(r) != 4 for r in rows[2:]):
        fail(f"{path}: expected 256 lines 'code g_red g_green g_blue'")
    return np.array([[float(v) for v in r[1:]] for r in rows[2:]])


def write_response(path, response_bgr):
    g = np.log(response_bgr.reshape(-1, 3).astype(np.float64))[:, ::-1]  # RGB
    lines = ["urushi-response 1", f"levels {g.shape[0]}",
             "# code g_red g_green g_blue   (g = ln of the exposure E*dt that gives the code; Debevec-Malik)"]
    lines += [f"{z} {r:.9g} {gg:.9g} {b:.9g}" for z, (r, gg, b) in enumerate(g)]
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, path)


def write_radiance(path, hdr_bgr):
    if path.endswith(".npy"):
        tmp = path + ".tmp.npy"
        np.save(tmp, hdr_bgr[:, :, ::-1].astype(np.float32))
    else:
        tmp = path + ".tmp.exr"
        if not cv2.imwrite(tmp, hdr_bgr.astype(np.float32)):
            fail(f"{path}: OpenCV cannot write it (EXR needs OPENCV_IO_ENABLE_OPENEXR=1)")
    os.replace(tmp, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("bracket", help="bracket sidecar JSON")
    parser.add_argument("--radiance", help="merged radiance to write (.exr or .npy)")
    parser.add_argument("--response", help="response file to write (urushi-response 1)")
    parser.add_argument("--merge-with", help="merge with this response file instead of calibrating (e.g. the "
                        "truth's, to separate merge error from calibration error)")
    parser.add_argument("--runs", type=int, default=5, help="timed runs of each step (default 5)")
    parser.add_argument("--threads", type=int, default=-1, help="cv2.setNumThreads (default: OpenCV's choice)")
    args = parser.parse_args()
    if args.threads >= 0:
        cv2.setNumThreads(args.threads)

    images, times = load_bracket(args.bracket)
    calibrate = cv2.createCalibrateDebevec()
    merge = cv2.createMergeDebevec()
    if args.merge_with:
        g = read_response(args.merge_with)
        response = np.exp(g[:, ::-1]).astype(np.float32).reshape(-1, 1, 3)  # RGB -> OpenCV's BGR
        t_merge, hdr = median_seconds(lambda: merge.process(images, times, response), args.runs)
        print(f"merge with {args.merge_with}: merge_ms={t_merge * 1e3:.2f}")
        if args.radiance:
            write_radiance(args.radiance, hdr)
        return
    t_cal, response = median_seconds(lambda: calibrate.process(images, times), args.runs)
    t_merge, hdr = median_seconds(lambda: merge.process(images, times, response), args.runs)
    t_both, _ = median_seconds(lambda: merge.process(images, times, calibrate.process(images, times)), args.runs)

    h, w = images[0].shape[:2]
    print(f"bracket {args.bracket}: {len(images)} shots of {w}x{h}, OpenCV {cv2.__version__}, "
          f"{cv2.getNumThreads()} threads, median of {args.runs} runs")
    print(f"calibrate_ms={t_cal * 1e3:.2f} merge_ms={t_merge * 1e3:.2f} total_ms={t_both * 1e3:.2f}")
    if args.response:
        write_response(args.response, response)
    if args.radiance:
        write_radiance(args.radiance, hdr)


if __name__ == "__main__":
    main()
