#!/usr/bin/python3
"""Accuracy of a recovered camera response and/or merged radiance against the synthetic makie truth.

Response (--response, an "urushi-response 1" file): per channel, the error in stops
    e(z) = (g(z) - g_true(z) - offset) / ln 2
over the codes with non-negligible Debevec hat weight, min(z, 255 - z) >= 10 % of its peak (z = 13 .. 242),
where `offset` is the least-squares constant (the mean difference over those codes): Debevec-Malik recover g only
up to an additive constant per channel. Reported: RMS and worst |e|.

Radiance (--radiance, .exr or .npy float RGB): per channel, the global scale is fixed by one least-squares factor
in the log domain, s_c = exp(mean(ln L_true - ln L)) over the pixels with a positive finite L (a merge knows
radiance only up to the same unknown constant). Reported: median and 99th percentile of |ln(s L / L_true)| over
all pixels and channels, in the brightest 1 % of true radiance (the solid-gold highlights), and in the darkest 5 %
(the bare black lacquer). Pixels with L <= 0, NaN or infinite count as infinitely wrong and are counted.
"""
import argparse
import json
import math
import os
import sys

os.environ.setdefault("OPENCV_IO_ENABLE_OPENEXR", "1")

import cv2  # noqa: E402
import numpy as np  # noqa: E402

HAT_FRACTION = 0.10
BRIGHT_FRACTION = 0.01
DARK_FRACTION = 0.05


def fail(message):
    print(f"hdr_accuracy: {message}", file=sys.stderr)
    sys.exit(1)


def read_response(path):
    try:
        with open(path, encoding="utf-8") as f:
            lines = [line.split() for line in f if line.strip() and not line.startswith("#")]
    except OSError as e:
        fail(f"{path}: {e}")
    if not lines or lines[0] != ["urushi-response", "1"] or len(lines) < 2 or lines[1][0] != "levels":
        fail(f"{path}: not an 'urushi-response 1' file")
    levels = int(lines[1][1])
    rows = lines[2:]
    if len(rows) != levels or any(len(r) != 4 or int(r[0]) != z for z, r in enumerate(rows)):
        fail(f"{path}: expected {levels} lines 'code g_red g_green g_blue'")
    return np.array([[float(v) for v in r[1:]] for r in rows])


def read_rgb(path):
    if path.endswith(".npy"):
        image = np.load(path)
    else:
        image = cv2.imread(path, cv2.IMREAD_UNCHANGED | cv2.IMREAD_ANYDEPTH)
        if image is None:
            fail(f"{path}: cannot read the image")
        image = image[:, :, 2::-1] if image.shape[2] >= 3 else image  # BGR(A) -> RGB
    if image.ndim != 3 or image.shape[2] < 3:
        fail(f"{path}: expected an RGB image")
    return image[:, :, :3].astype(np.float64)


def response_error(truth, g):
    g_true = np.array([truth["response"]["g_red"], truth["response"]["g_green"], truth["response"]["g_blue"]]).T
    if g.shape != g_true.shape:
        fail(f"response has {g.shape[0]} levels, the truth {g_true.shape[0]}")
    top = g.shape[0] - 1
    z = np.arange(g.shape[0])
    used = np.minimum(z, top - z) >= HAT_FRACTION * (top / 2)
    d = g[used] - g_true[used]
    e = (d - d.mean(axis=0)) / math.log(2)
    out = {"codes": f"{z[used][0]}..{z[used][-1]}"}
    for c, name in enumerate(("red", "green", "blue")):
        out[name] = {"rms_stops": float(np.sqrt(np.mean(e[:, c] ** 2))), "worst_stops": float(np.abs(e[:, c]).max())}
    out["all"] = {"rms_stops": float(np.sqrt(np.mean(e ** 2))), "worst_stops": float(np.abs(e).max())}
    return out


def radiance_error(truth_rgb, rgb):
    if rgb.shape != truth_rgb.shape:
        fail(f"radiance is {rgb.shape[1]}x{rgb.shape[0]}, the truth {truth_rgb.shape[1]}x{truth_rgb.shape[0]}")
    valid = np.isfinite(rgb) & (rgb > 0)
    log_true = np.log(truth_rgb)
    log_l = np.where(valid, np.log(np.where(valid, rgb, 1.0)), 0.0)
    scales = []
    error = np.full(rgb.shape, np.inf)
    for c in range(3):
        v = valid[:, :, c]
        offset = float(np.mean(log_true[:, :, c][v] - log_l[:, :, c][v]))
        scales.append(math.exp(offset))
        error[:, :, c] = np.where(v, np.abs(log_l[:, :, c] + offset - log_true[:, :, c]), np.inf)
    brightness = truth_rgb.mean(axis=2)
    bright = brightness >= np.quantile(brightness, 1 - BRIGHT_FRACTION)
    dark = brightness <= np.quantile(brightness, DARK_FRACTION)

    def stats(mask):
        e = error[mask].ravel()
        return {"median_ln": float(np.median(e)), "p99_ln": float(np.quantile(e, 0.99)), "pixels": int(mask.sum())}

    return {"scale_per_channel": scales, "invalid_values": int((~valid).sum()),
            "all": stats(np.ones(brightness.shape, bool)), "brightest_1pct": stats(bright),
            "darkest_5pct": stats(dark)}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("truth", help="truth.json written by make_makie_fixtures")
    parser.add_argument("--response", help="recovered response file (urushi-response 1)")
    parser.add_argument("--radiance", help="merged radiance (.exr or .npy)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args()
    if not args.response and not args.radiance:
        fail("give --response and/or --radiance")
    try:
        with open(args.truth, encoding="utf-8") as f:
            truth = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{args.truth}: {e}")
    if truth.get("format") != "urushi-makie-truth 1":
        fail(f"{args.truth}: not an 'urushi-makie-truth 1' file")

    report = {}
    if args.response:
        report["response"] = response_error(truth, read_response(args.response))
    if args.radiance:
        truth_path = os.path.join(os.path.dirname(os.path.abspath(args.truth)), truth["maps"]["radiance"])
        report["radiance"] = radiance_error(read_rgb(truth_path), read_rgb(args.radiance))
    if args.json:
        print(json.dumps(report, indent=2))
        return
    if "response" in report:
        r = report["response"]
        print(f"response (codes {r['codes']}, stops after the best offset per channel):")
        for name in ("red", "green", "blue", "all"):
            print(f"  {name:5s} rms={r[name]['rms_stops']:.4f} worst={r[name]['worst_stops']:.4f}")
    if "radiance" in report:
        r = report["radiance"]
        print("radiance |ln(L/L_true)| after one least-squares log-domain scale per channel "
              f"(scales {', '.join(f'{s:.4g}' for s in r['scale_per_channel'])}; "
              f"{r['invalid_values']} non-positive or non-finite values):")
        for key in ("all", "brightest_1pct", "darkest_5pct"):
            s = r[key]
            print(f"  {key:14s} median={s['median_ln']:.4f} p99={s['p99_ln']:.4f} ({s['pixels']} pixels)")


if __name__ == "__main__":
    main()
