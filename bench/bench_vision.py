# SPDX-License-Identifier: MIT
"""Vision front-end throughput (images per second), whole pipeline from a decoded BGR image.

Sizes: 3840x2160 (the camera of Table 1) and 1280x720, one realistic kerb image each
(``octofuzz.vision.realistic``, seed 2026, index 0). Per method, the realistic
(orientation-free: axis search + rectified strip, the default) pipeline beside the
current horizontal one (``orient=False``) on the same image, and the realistic one's
cost as a multiple of the horizontal one's (wall-clock time and CPU time per image).
Default parameters work on an image whose longer side is 640 pixels (area-reduced);
``mexhat full-res`` runs the Mexican-hat method on every input pixel (``work_width=0``,
1280x720 only, horizontal pipeline). OpenCV uses the threads it decides
(``cv2.getNumThreads()`` is printed); ``cpu ms/image`` is the process CPU time (all
threads), a check on wall-clock figures taken on a busy machine.
"""

from __future__ import annotations

import time

import cv2

from octofuzz.vision.params import DEFAULT_PARAMS
from octofuzz.vision.pipeline import analyse_image
from octofuzz.vision.realistic import draw_realistic_scene

__all__ = ["main"]

SIZES = ((3840, 2160), (1280, 720))
REALISTIC = DEFAULT_PARAMS
HORIZONTAL = DEFAULT_PARAMS.with_(orient=False)


def _rate(image, method, params, repeats):
    analyse_image(image, method, params)  # warm-up (caches, Hopfield spec)
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(repeats):
        analyse_image(image, method, params)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return repeats / wall, 1000 * cpu / repeats


def _row(w, h, name, rate, cpu_ms, extra=""):
    print(
        f"{w:>5}x{h:<4}  {name:22} {rate:9.2f}  {1000 / rate:9.1f}  {cpu_ms:12.1f}  {extra}",
        flush=True,
    )


def main() -> int:
    print(f"opencv {cv2.__version__}, threads {cv2.getNumThreads()}")
    print(f"{'size':>10}  {'pipeline':22} {'images/s':>9}  {'ms/image':>9}  {'cpu ms/image':>12}")
    for w, h in SIZES:
        image = draw_realistic_scene(2026, 0, w, h).image
        for method in ("gabor", "mexhat"):
            real = _rate(image, method, REALISTIC, 5)
            hor = _rate(image, method, HORIZONTAL, 5)
            ratio = f"{hor[0] / real[0]:.2f}x wall, {real[1] / hor[1]:.2f}x CPU of the horizontal"
            _row(w, h, f"{method} realistic", *real, ratio)
            _row(w, h, f"{method} horizontal", *hor)
        if w <= 1280:  # full resolution at 4K takes tens of seconds per image
            _row(
                w,
                h,
                "mexhat full-res horiz.",
                *_rate(image, "mexhat", HORIZONTAL.with_(work_width=0), 2),
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
