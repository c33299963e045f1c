#!/usr/bin/env python3
"""Accuracy of a makie texture (paper section 4.2, Eqs. 1-4) against the synthetic item's truth.

The texture is the linear OpenEXR that `urushi makie --exr` writes: RGB = the residual (the urushi's part of the
radiance, times the command's display scale), A = p. The truth is fixtures/makie: truth_p.exr (p) and
truth_q.exr (q_1..q_3) with the nominal colours of truth.json, and truth_radiance.exr (T).

- p: |A - p_true| over every texel, mean and 99th percentile; the same over the texels where gold and urushi mix
  (0 < p_true < 1: the bokashi mist, sprinkles and edges), where Eq. 4 is an approximation.
- residual: the true residual is T - p_true * m, with m the nominal metal colour (the item's own colours vary by
  up to 2 % over it, so this reference carries that much uncertainty where p_true > 0). The texture's residual
  has an unknown scale per channel (the HDR merge's free constant, and the display scale), fixed by one
  least-squares factor per channel in the log domain over the texels without metal (p_true = 0), as
  hdr_accuracy.py fixes the merge's. Reported: median and 99th percentile of |ln(s R / R_true)| over the texels
  without metal, and mean and 99th percentile of |s R - R_true| over the texels with metal (p_true > 0) in units
  of the metal's strongest channel: there the residual is a small difference of large values, and its error
  scales with the metal, not with the urushi.

Needs Debian's python3-opencv and python3-numpy (/usr/bin/python3); nothing in the build does.
"""
import argparse
import json
import os
import sys

os.environ.setdefault("OPENCV_IO_ENABLE_OPENEXR", "1")

import cv2  # noqa: E402
import numpy as np  # noqa: E402


def fail(message):
    print(f"makie_accuracy: {message}", file=sys.stderr)
    sys.exit(1)


def read_rgba(path):
    image = cv2.imread(path, cv2.IMREAD_UNCHANGED | cv2.IMREAD_ANYDEPTH)
    if image is None:
        fail(f"{path}: cannot read the image")
    if image.ndim != 3 or image.shape[2] < 3:
        fail(f"{path}: expected an RGB(A) image")
    rgb = image[:, :, 2::-1].astype(np.float64)
    alpha = image[:, :, 3].astype(np.float64) if image.shape[2] == 4 else np.ones(rgb.shape[:2])
    return rgb, alpha


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("truth", help="truth.json written by make_makie_fixtures")
    parser.add_argument("texture", help="the texture EXR written by `urushi makie --exr`")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args()

    try:
        with open(args.truth, encoding="utf-8") as f:
            truth = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{args.truth}: {e}")
    folder = os.path.dirname(os.path.abspath(args.truth))
    p_true = read_rgba(os.path.join(folder, "truth_p.exr"))[0][:, :, 0]
    radiance = read_rgba(os.path.join(folder, "truth_radiance.exr"))[0]
    metal = np.array(truth["metal"]["m"], dtype=np.float64)
    residual, p = read_rgba(args.texture)
    if residual.shape != radiance.shape:
        fail(f"{args.texture}: {residual.shape[1]}x{residual.shape[0]}, the truth is "
             f"{radiance.shape[1]}x{radiance.shape[0]}")

    out = {}
    dp = np.abs(p - p_true)
    mixed = (p_true > 0.0) & (p_true < 1.0)
    out["p_all"] = (float(dp.mean()), float(np.percentile(dp, 99)))
    out["p_mixed"] = (float(dp[mixed].mean()), float(np.percentile(dp[mixed], 99)))

    r_true = np.maximum(radiance - p_true[:, :, None] * metal, 0.0)
    bare = p_true == 0.0
    scale = np.ones(3)
    for c in range(3):
        ok = bare & (residual[:, :, c] > 0) & (r_true[:, :, c] > 0)
        if not ok.any():
            fail(f"{args.texture}: no positive residual where the truth has no metal")
        scale[c] = np.exp(np.mean(np.log(r_true[:, :, c][ok]) - np.log(residual[:, :, c][ok])))
    scaled = residual * scale
    with np.errstate(divide="ignore", invalid="ignore"):
        log_error = np.abs(np.log(scaled[bare] / r_true[bare]))
    log_error = np.where(np.isfinite(log_error), log_error, np.inf)
    out["residual_bare_ln"] = (float(np.median(log_error)), float(np.percentile(log_error, 99)))
    gilded = p_true > 0.0
    absolute = np.abs(scaled - r_true)[gilded] / metal.max()
    out["residual_metal_abs"] = (float(absolute.mean()), float(np.percentile(absolute, 99)))
    out["scale"] = scale.tolist()

    if args.json:
        print(json.dumps(out))
        return
    print(f"p: |p - p_true| mean={out['p_all'][0]:.4f} p99={out['p_all'][1]:.4f} over {dp.size} texels; "
          f"where gold and urushi mix mean={out['p_mixed'][0]:.4f} p99={out['p_mixed'][1]:.4f} "
          f"({int(mixed.sum())} texels)")
    print(f"residual: |ln(sR/R_true)| without metal median={out['residual_bare_ln'][0]:.4f} "
          f"p99={out['residual_bare_ln'][1]:.4f} ({int(bare.sum())} texels); with metal |sR - R_true| / max(m) "
          f"mean={out['residual_metal_abs'][0]:.4f} p99={out['residual_metal_abs'][1]:.4f} "
          f"(scales {', '.join(f'{s:.4g}' for s in scale)})")


if __name__ == "__main__":
    main()
